#include "submap.hpp"

#include <cmath>

#include "scan_grid.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/mapping/log_odds_grid.hpp"

namespace sensornet::backend {

void Submap::insert(std::size_t scan, const Pose2D& pose, const std::vector<Point2D>& returns,
                    double resolution, double pose_variance_xy, double pose_variance_theta) {
  scans.push_back(scan);
  scan_poses.push_back(pose);
  position_sum_.x += pose.x;
  position_sum_.y += pose.y;
  const double n = static_cast<double>(scans.size());
  center = {position_sum_.x / n, position_sum_.y / n};
  variance_xy_sum_ += pose_variance_xy;
  variance_theta_sum_ += pose_variance_theta;
  variance_xy = variance_xy_sum_ / n;
  variance_theta = variance_theta_sum_ / n;
  const std::size_t before = points.size();
  const geometry::PointTransform to_submap(pose);
  for (const Point2D& r : returns) {
    const Point2D p = to_submap(r);
    const auto cx = static_cast<int64_t>(std::floor(p.x / resolution));
    const auto cy = static_cast<int64_t>(std::floor(p.y / resolution));
    if (cells_.insert((cx << 32) ^ (cy & 0xffffffff)).second) points.push_back(p);
  }
  if (target && points.size() > before) {
    target->add({points.begin() + static_cast<std::ptrdiff_t>(before), points.end()});
  }
}

void Submap::finish(const std::vector<FrontEndScan>& all_scans, const BackendOptions& options) {
  build_searcher(all_scans, options);
  finished = true;
  cells_ = {};
  target.reset();
}

mapping::LogOddsGrid Submap::grid(const std::vector<FrontEndScan>& all_scans,
                                  const BackendOptions& options) const {
  Box box;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    add_rays(box, all_scans[scans[i]], scan_poses[i], options.max_range);
  }
  mapping::LogOddsGrid g(geometry_for(box, options.resolution));
  for (std::size_t i = 0; i < scans.size(); ++i) {
    insert_rays(g, all_scans[scans[i]], scan_poses[i], options.max_range);
  }
  return g;
}

void Submap::build_searcher(const std::vector<FrontEndScan>& all_scans,
                            const BackendOptions& options) {
  registration::GlobalSearchOptions search;
  search.min_score = options.search_min_score;
  search.threads = options.search_threads;
  search.partitions = options.search_partitions;
  searcher = std::make_unique<registration::GlobalSearcher>(
      grid(all_scans, options).to_occupancy_grid(), search);
}

}  // namespace sensornet::backend

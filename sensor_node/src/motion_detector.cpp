#include "sensornet/sensor_node/motion_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sensornet::sensor_node {

void MotionDetectorOptions::validate() const {
  if (!(free_probability > 0.0 && free_probability < 0.5)) {
    throw std::invalid_argument("motion.free_probability must be in (0, 0.5), is " +
                                std::to_string(free_probability));
  }
  if (min_points == 0) throw std::invalid_argument("motion.min_points must be >= 1");
  if (!(margin >= 0.0)) throw std::invalid_argument("motion.margin must be >= 0");
  if (!(range_cutoff > 0.0)) throw std::invalid_argument("motion.range_cutoff must be > 0");
}

MotionDetector::MotionDetector(const MotionDetectorOptions& options) : options_(options) {
  options_.validate();
}

bool MotionDetector::free_at(const mapping::LogOddsGrid& map, double x, double y) const {
  const mapping::CellIndex c = map.geometry().world_to_cell({x, y});
  if (!map.geometry().contains(c) || !map.observed(c)) return false;
  return map.probability(c) < options_.free_probability;
}

std::optional<MotionEvent> MotionDetector::detect(const mapping::LogOddsGrid& map,
                                                  const LaserScan& scan, const Pose2D& lidar_pose,
                                                  std::vector<uint8_t>* moving_beams) const {
  MotionEvent event;
  if (moving_beams != nullptr) moving_beams->assign(scan.ranges.size(), 0);
  const double step = map.geometry().resolution() * 0.5;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < double{scan.range_min} || r >= double{scan.range_max} ||
        r > options_.range_cutoff) {
      continue;
    }
    const double a = lidar_pose.theta + double{scan.angle_min} +
                     static_cast<double>(i) * double{scan.angle_increment};
    const double c = std::cos(a);
    const double s = std::sin(a);
    bool moving = true;
    // Free before and after the point along the beam: a wall a little further or
    // nearer than measured would have left an occupied or unobserved cell here.
    for (double d = std::max(0.0, r - options_.margin); d <= r + options_.margin && moving;
         d += step) {
      moving = free_at(map, lidar_pose.x + d * c, lidar_pose.y + d * s);
    }
    if (!moving) continue;
    event.points.push_back({lidar_pose.x + r * c, lidar_pose.y + r * s});
    if (moving_beams != nullptr) (*moving_beams)[i] = 1;
  }
  if (event.points.size() < options_.min_points) return std::nullopt;
  event.point_count = static_cast<uint32_t>(event.points.size());
  event.region_min = event.region_max = event.points.front();
  Point2D sum;
  for (const auto& p : event.points) {
    event.region_min = {std::min(event.region_min.x, p.x), std::min(event.region_min.y, p.y)};
    event.region_max = {std::max(event.region_max.x, p.x), std::max(event.region_max.y, p.y)};
    sum = {sum.x + p.x, sum.y + p.y};
  }
  const auto n = static_cast<double>(event.points.size());
  event.centroid = {sum.x / n, sum.y / n};
  event.sensor_id = scan.sensor_id;
  event.header = scan.header;
  return event;
}

}  // namespace sensornet::sensor_node

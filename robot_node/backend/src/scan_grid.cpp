#include "scan_grid.hpp"

#include <algorithm>
#include <cmath>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/mapping/ray_traversal.hpp"

namespace sensornet::backend {
namespace {

// The ray's end cut to max_range from the lidar; `hit` cleared when cut.
Point2D cut_ray(const Point2D& origin, const Point2D& end, double max_range, bool& hit) {
  const double dx = end.x - origin.x;
  const double dy = end.y - origin.y;
  const double length = std::hypot(dx, dy);
  if (length <= max_range) return end;
  hit = false;
  const double f = max_range / length;
  return {origin.x + f * dx, origin.y + f * dy};
}

}  // namespace

std::vector<Point2D> hit_points(const FrontEndScan& scan, double max_range) {
  std::vector<Point2D> points;
  points.reserve(scan.ray_ends.size());
  for (std::size_t i = 0; i < scan.ray_ends.size(); ++i) {
    const Point2D& p = scan.ray_ends[i];
    if (scan.hit[i] == 0 || !std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    if (std::hypot(p.x - scan.lidar_origin.x, p.y - scan.lidar_origin.y) > max_range) continue;
    points.push_back(p);
  }
  return points;
}

double rms_range(const std::vector<Point2D>& points) {
  if (points.empty()) return 1.0;
  double sum = 0.0;
  for (const Point2D& p : points) sum += p.x * p.x + p.y * p.y;
  return std::max(1e-3, std::sqrt(sum / static_cast<double>(points.size())));
}

void Box::add(const Point2D& p) {
  min_x = std::min(min_x, p.x);
  min_y = std::min(min_y, p.y);
  max_x = std::max(max_x, p.x);
  max_y = std::max(max_y, p.y);
}

void add_rays(Box& box, const FrontEndScan& scan, const Pose2D& pose, double max_range) {
  const geometry::PointTransform to_map(pose);
  box.add(to_map(scan.lidar_origin));
  for (std::size_t i = 0; i < scan.ray_ends.size(); ++i) {
    const Point2D& p = scan.ray_ends[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    bool hit = true;
    box.add(to_map(cut_ray(scan.lidar_origin, p, max_range, hit)));
  }
}

mapping::GridGeometry geometry_for(const Box& box, double resolution) {
  if (box.empty()) return mapping::GridGeometry(resolution, {0.0, 0.0, 0.0}, 1, 1);
  // The origin on the resolution lattice, so that grids of the same run share cell edges.
  const double x0 = (std::floor(box.min_x / resolution) - 1.0) * resolution;
  const double y0 = (std::floor(box.min_y / resolution) - 1.0) * resolution;
  const int w = static_cast<int>(std::ceil((box.max_x - x0) / resolution)) + 2;
  const int h = static_cast<int>(std::ceil((box.max_y - y0) / resolution)) + 2;
  return mapping::GridGeometry(resolution, {x0, y0, 0.0}, w, h);
}

mapping::GridGeometry block_geometry_for(const Box& box, double resolution, int block) {
  const mapping::GridGeometry tight = geometry_for(box, resolution);
  if (box.empty()) return tight;
  // Cell indices on the lattice: the tight grid's origin is a whole number of cells.
  const auto x0 = static_cast<int64_t>(std::llround(tight.origin().x / resolution));
  const auto y0 = static_cast<int64_t>(std::llround(tight.origin().y / resolution));
  auto down = [block](int64_t v) {
    const int64_t b = block;
    return (v >= 0 ? v / b : -((-v + b - 1) / b)) * b;
  };
  auto up = [&down](int64_t v) { return -down(-v); };
  const int64_t bx0 = down(x0), by0 = down(y0);
  const int64_t bx1 = up(x0 + tight.width()), by1 = up(y0 + tight.height());
  return mapping::GridGeometry(
      resolution,
      {static_cast<double>(bx0) * resolution, static_cast<double>(by0) * resolution, 0.0},
      static_cast<int>(bx1 - bx0), static_cast<int>(by1 - by0));
}

OccupancyGrid crop(const OccupancyGrid& grid, const mapping::GridGeometry& tight) {
  const auto dx =
      static_cast<std::size_t>(std::llround((tight.origin().x - grid.origin.x) / grid.resolution));
  const auto dy =
      static_cast<std::size_t>(std::llround((tight.origin().y - grid.origin.y) / grid.resolution));
  OccupancyGrid out;
  out.header = grid.header;
  out.map_id = grid.map_id;
  out.resolution = grid.resolution;
  out.width = static_cast<uint32_t>(tight.width());
  out.height = static_cast<uint32_t>(tight.height());
  out.origin = tight.origin();
  out.data.resize(std::size_t{out.width} * out.height);
  for (std::size_t y = 0; y < out.height; ++y) {
    const auto from = grid.data.begin() + static_cast<std::ptrdiff_t>((y + dy) * grid.width + dx);
    std::copy(from, from + out.width,
              out.data.begin() + static_cast<std::ptrdiff_t>(y * out.width));
  }
  return out;
}

void insert_rays(mapping::LogOddsGrid& grid, const FrontEndScan& scan, const Pose2D& pose,
                 double max_range) {
  const mapping::GridGeometry& g = grid.geometry();
  const geometry::PointTransform to_map(pose);
  const Point2D origin = g.world_to_grid(to_map(scan.lidar_origin));
  std::vector<Point2D> ends(scan.ray_ends.size());
  std::vector<uint8_t> hits(scan.ray_ends.size(), 0);
  const auto stamp = grid.begin_scan();
  // Hits first, so that a grazing neighbour ray does not clear a wall cell in this scan.
  for (std::size_t i = 0; i < scan.ray_ends.size(); ++i) {
    const Point2D& p = scan.ray_ends[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    bool hit = scan.hit[i] != 0;
    ends[i] = g.world_to_grid(to_map(cut_ray(scan.lidar_origin, p, max_range, hit)));
    hits[i] = hit ? 1 : 2;  // 0: skipped ray
    if (!hit) continue;
    // The traversal's own end cell, so that the miss pass below skips exactly this cell.
    const mapping::SegmentTraversal t(origin, ends[i]);
    if (t.valid() && g.contains(t.last_cell())) {
      grid.apply_once(g.index(t.last_cell()), grid.hit_delta(), stamp);
    }
  }
  for (std::size_t i = 0; i < ends.size(); ++i) {
    if (hits[i] == 0) continue;
    mapping::SegmentTraversal t(origin, ends[i]);
    if (!t.valid()) continue;
    while (true) {
      const bool last = t.at_end();
      if (last && hits[i] == 1) break;  // the hit cell: already done
      if (g.contains(t.cell())) grid.apply_once(g.index(t.cell()), grid.miss_delta(), stamp);
      if (last) break;
      t.advance();
    }
  }
}

}  // namespace sensornet::backend

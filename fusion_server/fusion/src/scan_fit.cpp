#include "sensornet/fusion/scan_fit.hpp"

#include <cmath>
#include <stdexcept>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::fusion {

void ScanFitOptions::validate() const {
  if (!(wall_distance > 0.0))
    throw std::invalid_argument("ScanFitOptions.wall_distance: must be > 0");
  if (!(range_cutoff > 0.0))
    throw std::invalid_argument("ScanFitOptions.range_cutoff: must be > 0");
  if (occupied_threshold < 1 || occupied_threshold > 100)
    throw std::invalid_argument("ScanFitOptions.occupied_threshold: must be in 1..100");
}

ScanFit::ScanFit(const OccupancyGrid& robot_map, const ScanFitOptions& options)
    : options_(options),
      resolution_(robot_map.resolution),
      origin_(robot_map.origin),
      width_(static_cast<int>(robot_map.width)),
      height_(static_cast<int>(robot_map.height)),
      cell_(robot_map.data.size(), 0) {
  options_.validate();
  if (!(resolution_ > 0.0) || robot_map.data.size() != std::size_t(width_) * std::size_t(height_)) {
    throw std::invalid_argument("ScanFit: the robot map is empty or inconsistent");
  }
  const int r = static_cast<int>(std::ceil(options_.wall_distance / resolution_));
  const double r2 = (options_.wall_distance / resolution_) * (options_.wall_distance / resolution_);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const int8_t v = robot_map.data[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
      if (v < 0) continue;
      uint8_t& c = cell_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
      if (c == 0) c = 1;
      if (v < options_.occupied_threshold) continue;
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_ || dx * dx + dy * dy > r2) continue;
          cell_[std::size_t(ny) * std::size_t(width_) + std::size_t(nx)] = 2;
        }
      }
    }
  }
}

Fit ScanFit::fit(const LaserScan& scan, const Pose2D& lidar_pose) const {
  Fit f;
  const double inv = 1.0 / resolution_;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = static_cast<double>(scan.ranges[i]);
    if (!std::isfinite(r) || r <= 0.0 || r < static_cast<double>(scan.range_min) ||
        r >= static_cast<double>(scan.range_max) || r > options_.range_cutoff) {
      continue;
    }
    const double a = static_cast<double>(scan.angle_min) +
                     static_cast<double>(i) * static_cast<double>(scan.angle_increment);
    const Point2D w = geometry::transform(lidar_pose, {r * std::cos(a), r * std::sin(a)});
    double gx = w.x - origin_.x;
    double gy = w.y - origin_.y;
    if (origin_.theta != 0.0) {  // a map_server origin may carry a yaw: into the grid's axes
      const double c = std::cos(origin_.theta), s = std::sin(origin_.theta);
      const double rx = c * gx + s * gy;
      gy = -s * gx + c * gy;
      gx = rx;
    }
    const long x = static_cast<long>(std::floor(gx * inv));
    const long y = static_cast<long>(std::floor(gy * inv));
    if (x < 0 || y < 0 || x >= width_ || y >= height_) continue;
    const uint8_t c = cell_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
    if (c == 0) continue;
    ++f.judged;
    if (c == 2) ++f.fitting;
  }
  return f;
}

}  // namespace sensornet::fusion

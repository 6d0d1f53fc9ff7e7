#include "sensornet/slam/sensor_evidence.hpp"

#include <algorithm>
#include <cmath>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::slam {

namespace {

// What fusion_server sends is checked there, but the robot takes what arrives: a map whose
// cells do not match its size, a resolution no lidar map has (a cell sampled thousands of times),
// or a pose or origin not finite or a thousand kilometres out (cell indices overflow) is left
// out (found by fuzzing, tests/fuzz/crashes/robot_core/).
bool usable(const PlacedSensorMap& s) {
  constexpr double kMaxPosition = 1e6;
  auto placed = [](const Pose2D& p) {
    return std::abs(p.x) <= kMaxPosition && std::abs(p.y) <= kMaxPosition && std::isfinite(p.theta);
  };
  const auto& m = s.map;
  return m.data.size() == std::size_t{m.width} * m.height && m.resolution >= 1e-3 &&
         m.resolution <= 1.0 && placed(m.origin) && placed(s.pose);
}

}  // namespace

SensorEvidence::SensorEvidence(const MapModel& model, const std::vector<PlacedSensorMap>& sensors)
    : inv_resolution_(1.0 / model.resolution),
      obstacles_(model),
      coverage_(0),
      sensors_(sensors.size()) {
  std::vector<Point2D> ends;
  std::vector<uint8_t> hits;
  for (const auto& s : sensors) {
    const auto& m = s.map;
    if (!usable(s)) continue;
    // Sample each sensor cell at the robot map's resolution or finer.
    const int sub = std::max(1, static_cast<int>(std::ceil(m.resolution * inv_resolution_)));
    for (uint32_t y = 0; y < m.height; ++y) {
      for (uint32_t x = 0; x < m.width; ++x) {
        const int8_t v = m.data[std::size_t{y} * m.width + x];
        if (v < 0) continue;
        for (int sy = 0; sy < sub; ++sy) {
          for (int sx = 0; sx < sub; ++sx) {
            // Cell centre in the sensor frame (origin = pose of cell (0,0)'s corner), then world.
            const Point2D local = geometry::transform(
                m.origin,
                {(x + (sx + 0.5) / sub) * m.resolution, (y + (sy + 0.5) / sub) * m.resolution});
            const Point2D w = geometry::transform(s.pose, local);
            const int cx = static_cast<int>(std::floor(w.x * inv_resolution_));
            const int cy = static_cast<int>(std::floor(w.y * inv_resolution_));
            if (coverage_.get(cx, cy) == 0) {
              coverage_.at(cx, cy) = 1;
              ++covered_count_;
            }
            if (v >= 65 && sx == 0 && sy == 0) {
              // An obstacle: a zero-length "ray" ending in its cell marks it occupied.
              obstacles_.insert_rays(w, {w}, {1});
            }
          }
        }
      }
    }
  }
}

double SensorEvidence::log_likelihood(const std::vector<Point2D>& points, const Pose2D& pose,
                                      double z_random, double temperature) const {
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  double sum = 0.0;
  for (const auto& p : points) {
    const double x = pose.x + c * p.x - s * p.y;
    const double y = pose.y + s * p.x + c * p.y;
    if (!covered(x, y)) continue;
    sum += std::log(z_random + (1.0 - z_random) * obstacles_.field(x, y));
  }
  return sum / temperature;
}

}  // namespace sensornet::slam

#include "sensornet/robot_node/odometry_buffer.hpp"

#include <algorithm>
#include <cmath>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::robot_node {

void OdometryBuffer::add(double t, const Pose2D& pose) {
  // A NaN stamp would pass the order check (every comparison with NaN is false) and then
  // poison every interpolation across it.
  // A pose that is not finite, or a thousand kilometres out (no building's; beyond it cell
  // arithmetic loses its metres and grid sizes overflow), would reach FastSLAM, the back end's
  // grids and the pose graph (which throws on it) through every interpolation (found by
  // fuzzing, tests/fuzz/crashes/robot_core/).
  constexpr double kMaxPosition = 1e6;
  if (!std::isfinite(t) || (!samples_.empty() && t <= samples_.back().t) ||
      !(std::abs(pose.x) <= kMaxPosition) || !(std::abs(pose.y) <= kMaxPosition) ||
      !(std::abs(pose.theta) <= kMaxPosition)) {  // a heading of 1e300 interpolates to NaN
    ++dropped_;
    return;
  }
  samples_.push_back({t, pose});
  while (samples_.size() > 2 && samples_.front().t < t - keep_) samples_.pop_front();
}

std::optional<Pose2D> OdometryBuffer::at(double t) const {
  if (samples_.empty() || !(t >= samples_.front().t && t <= samples_.back().t)) return std::nullopt;
  const auto it = std::lower_bound(samples_.begin(), samples_.end(), t,
                                   [](const Sample& s, double v) { return s.t < v; });
  if (it->t == t || it == samples_.begin()) return it->pose;
  const auto prev = std::prev(it);
  return geometry::interpolate(prev->pose, it->pose, (t - prev->t) / (it->t - prev->t));
}

std::optional<double> OdometryBuffer::newest() const {
  if (samples_.empty()) return std::nullopt;
  return samples_.back().t;
}

}  // namespace sensornet::robot_node

#include "sensornet/sim/simulated_lidar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace sensornet::sim {

SimulatedLidar::SimulatedLidar(std::shared_ptr<const World> world, DeviceModel model, uint64_t seed,
                               SimulatedLidarOptions options)
    : world_(std::move(world)), model_(std::move(model)), options_(std::move(options)), rng_(seed) {
  if (!world_) throw std::invalid_argument("SimulatedLidar: world is null");
  model_.validate();
}

double SimulatedLidar::gaussian() {
  // Box-Muller from two 53-bit uniforms: portable and bit-reproducible for one engine.
  constexpr double kScale = 0x1.0p-53;
  const double u1 = 1.0 - static_cast<double>(rng_() >> 11) * kScale;  // (0, 1]
  const double u2 = static_cast<double>(rng_() >> 11) * kScale;        // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

LaserScan empty_scan(const DeviceModel& model, Time stamp, const std::string& frame_id,
                     const std::string& sensor_id) {
  LaserScan scan;
  scan.header.stamp = stamp;
  scan.header.frame_id = frame_id;
  scan.sensor_id = sensor_id;
  scan.angle_min = model.angle_min;
  scan.angle_increment = model.angle_increment;
  scan.time_increment = model.time_increment;
  scan.scan_time = model.scan_time;
  scan.range_min = model.range_min;
  scan.range_max = model.range_max;
  scan.ranges.resize(model.beams);
  return scan;
}

const std::vector<double>& SimulatedLidar::walls_from(const Pose2D& pose) {
  if (walls_pose_ == pose) return walls_;
  walls_.resize(model_.beams);
  for (uint32_t i = 0; i < model_.beams; ++i) {
    walls_[i] = world_->cast(pose.x, pose.y, pose.theta + model_.angle_of(i), model_.range_max);
  }
  walls_pose_ = pose;
  return walls_;
}

LaserScan SimulatedLidar::scan_at(const Pose2D& sensor_pose, Time stamp) {
  LaserScan scan = empty_scan(model_, stamp, options_.frame_id, options_.sensor_id);

  const double t = stamp.seconds();
  const double range_min = model_.range_min;
  const double range_max = model_.range_max;
  const std::vector<double>& walls = walls_from(sensor_pose);
  for (uint32_t i = 0; i < model_.beams; ++i) {
    const double angle = sensor_pose.theta + model_.angle_of(i);
    const double d =
        std::min(walls[i], world_->cast_walkers(sensor_pose.x, sensor_pose.y, angle, range_max, t));
    const double z = gaussian();  // one draw per beam, hit or not
    if (std::isinf(d)) {
      scan.ranges[i] = std::numeric_limits<float>::infinity();
      continue;
    }
    if (d < range_min) {
      scan.ranges[i] = -std::numeric_limits<float>::infinity();
      continue;
    }
    double r = options_.noise ? d + model_.sigma_at(d) * z : d;
    if (model_.range_resolution > 0.0) {
      r = std::round(r / model_.range_resolution) * model_.range_resolution;
    }
    r = std::clamp(r, range_min, range_max);
    scan.ranges[i] = static_cast<float>(r);
  }
  return scan;
}

}  // namespace sensornet::sim

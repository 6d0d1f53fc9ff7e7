#include "sensornet/sim/simulated_lidar_source.hpp"

#include <cmath>
#include <stdexcept>
#include <thread>
#include <utility>

namespace sensornet::sim {

namespace {
int64_t now_ns() { return Time::now().nanoseconds(); }
}  // namespace

SimulatedLidarSource::SimulatedLidarSource(std::shared_ptr<const World> world, DeviceModel model,
                                           SimulatedLidarSourceOptions options)
    : lidar_(std::move(world), std::move(model), options.seed, options.lidar),
      options_(std::move(options)) {
  if (options_.scan_interval > 9) {
    throw std::invalid_argument("SimulatedLidarSource: scan_interval must be 0..9");
  }
  start_ns_ = options_.start_time ? options_.start_time->nanoseconds() : now_ns();
  // scan_time is a float (0.1F is 0.100000001 s): whole microseconds keep 0.1 s exact.
  period_ns_ = std::llround(double{lidar_.model().scan_time} * 1e6) * 1000 *
               (1 + int64_t{options_.scan_interval});
}

bool SimulatedLidarSource::finished() const {
  return options_.max_scans && produced_ >= *options_.max_scans;
}

Time SimulatedLidarSource::next_stamp() const {
  return Time::from_nanoseconds(start_ns_ + static_cast<int64_t>(produced_) * period_ns_);
}

std::optional<LaserScan> SimulatedLidarSource::next(std::chrono::milliseconds timeout) {
  if (finished()) return std::nullopt;
  if (options_.realtime) {
    const auto now = std::chrono::steady_clock::now();
    if (!wall_start_) wall_start_ = now;
    const auto due =
        *wall_start_ + std::chrono::nanoseconds(static_cast<int64_t>(produced_) * period_ns_);
    if (due > now + timeout) {
      std::this_thread::sleep_until(now + timeout);
      ++stats_.timeouts;
      return std::nullopt;
    }
    std::this_thread::sleep_until(due);
  }
  LaserScan scan = lidar_.scan_at(options_.sensor_pose, next_stamp());
  ++produced_;
  ++stats_.scans;
  return scan;
}

lidar::LidarInfo SimulatedLidarSource::info() const {
  const DeviceModel& m = lidar_.model();
  lidar::LidarInfo info;
  info.model = m.name;
  info.serial = options_.serial;
  info.angle_min = m.angle_min;
  info.angle_increment = m.angle_increment;
  info.range_min = m.range_min;
  info.range_max = m.range_max;
  info.scan_time = m.scan_time;
  info.beams = m.beams;
  return info;
}

}  // namespace sensornet::sim

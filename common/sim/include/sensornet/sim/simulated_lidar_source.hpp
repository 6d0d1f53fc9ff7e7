#pragma once
// A fixed simulated sensor as a lidar::LidarSource: scans every scan_time (times
// 1 + scan_interval) on a simulated clock.
//   realtime = false: next() returns at once; the k-th scan is stamped start_time + k *
//     scan_time exactly (integer nanoseconds; scan_time rounded to whole microseconds,
//     so 0.1F gives 100'000'000 ns), whatever the timeout. For tests.
//   realtime = true: the k-th scan is released at wall (steady) time t0 + k * scan_time
//     (t0 = the first next() call), using sleep_until; if it is not due within `timeout`,
//     next() sleeps for the timeout and returns std::nullopt (counted in stats().timeouts).
//     Stamps are still start_time + k * scan_time. For the live demo.
// Not thread-safe.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "sensornet/lidar/lidar_source.hpp"
#include "sensornet/sim/simulated_lidar.hpp"

namespace sensornet::sim {

struct SimulatedLidarSourceOptions {
  Pose2D sensor_pose;              // world frame
  std::optional<Time> start_time;  // stamp of the first scan; default: system clock now
  bool realtime = false;
  std::optional<uint64_t> max_scans;  // then finished(); default: endless
  // Revolutions skipped between the scans reported, as SCIP 2.0's MD command's scan-interval
  // digit does (0..9): 0 every revolution (10 Hz on a URG-04LX), 9 one in ten (1 Hz).
  uint32_t scan_interval = 0;
  uint64_t seed = 1;
  SimulatedLidarOptions lidar;  // sensor_id, frame_id, noise
  std::string serial = "simulated";
};

class SimulatedLidarSource : public lidar::LidarSource {
 public:
  SimulatedLidarSource(std::shared_ptr<const World> world, DeviceModel model,
                       SimulatedLidarSourceOptions options = {});

  std::optional<LaserScan> next(std::chrono::milliseconds timeout) override;
  bool finished() const override;
  lidar::LidarInfo info() const override;
  lidar::LidarStats stats() const override { return stats_; }

  // Move the sensor (e.g. to simulate a displaced sensor); takes effect on the next scan.
  void set_pose(const Pose2D& pose) { options_.sensor_pose = pose; }
  const Pose2D& pose() const { return options_.sensor_pose; }
  // Stamp the next scan will carry.
  Time next_stamp() const;
  int64_t period_ns() const { return period_ns_; }

 private:
  SimulatedLidar lidar_;
  SimulatedLidarSourceOptions options_;
  int64_t start_ns_ = 0;
  int64_t period_ns_ = 0;
  uint64_t produced_ = 0;
  std::optional<std::chrono::steady_clock::time_point> wall_start_;
  lidar::LidarStats stats_;
};

}  // namespace sensornet::sim

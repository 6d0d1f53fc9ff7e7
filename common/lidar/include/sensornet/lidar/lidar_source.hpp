#pragma once
// One interface for every source of scans a sensor_node can read: a Hokuyo over
// SCIP 2.0, a simulated lidar, a recorded log.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "sensornet/messages/laser_scan.hpp"

namespace sensornet::lidar {

// What a source reports about itself (from the device, the model, or the log).
struct LidarInfo {
  std::string model;   // e.g. "URG-04LX-UG01", "UTM-30LX", "carmen-log"
  std::string serial;  // device serial number, or a description of the source
  float angle_min = 0.0F;
  float angle_increment = 0.0F;
  float range_min = 0.0F;
  float range_max = 0.0F;
  float scan_time = 0.0F;  // s per scan
  uint32_t beams = 0;
};

// Running counters, published in NodeStatus.
struct LidarStats {
  uint64_t scans = 0;
  uint64_t bad_frames = 0;  // malformed, truncated or failed checksum
  uint64_t resyncs = 0;     // garbage skipped to find the next frame
  uint64_t reopens = 0;     // device vanished and was opened again
  uint64_t timeouts = 0;    // no scan within the timeout
  std::string last_error;   // empty when none
};

class LidarSource {
 public:
  virtual ~LidarSource() = default;
  // The next scan; std::nullopt when none arrived within `timeout` (a device
  // that is gone or silent) or the source is exhausted (see finished()).
  // Recoverable faults are counted in stats(), never thrown.
  virtual std::optional<LaserScan> next(std::chrono::milliseconds timeout) = 0;
  // True once a finite source (a log) has nothing more to give.
  virtual bool finished() const { return false; }
  virtual LidarInfo info() const = 0;
  virtual LidarStats stats() const = 0;
};

}  // namespace sensornet::lidar

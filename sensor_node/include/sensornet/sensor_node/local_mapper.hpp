#pragma once
// A sensor's own pipeline, without DDS: each scan is checked for motion against the
// map so far, then inserted; the map is exported when enough of it changed. The
// sensor_node binary, the scenario runner and the tests all run this same code.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/mapping/inverse_sensor_model.hpp"
#include "sensornet/mapping/log_odds_grid.hpp"
#include "sensornet/messages/laser_scan.hpp"
#include "sensornet/messages/motion_event.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/sensor_node/motion_detector.hpp"

namespace sensornet::sensor_node {

struct LocalMapperOptions {
  std::string sensor_id;
  double resolution = 0.05;      // m per cell
  double size = 12.0;            // m: square map centred on the sensor
  Pose2D mounting;               // lidar pose in the sensor frame
  mapping::LogOddsOptions grid;  // log-odds model
  mapping::ScanInsertOptions insert;
  bool motion_enabled = true;
  uint32_t motion_warmup_scans = 20;  // the map must know free space first
  MotionDetectorOptions motion;
  void validate() const;
};

struct ScanResult {
  mapping::ScanInsertStats insert;
  std::optional<MotionEvent> motion;  // in the sensor frame
};

class LocalMapper {
 public:
  explicit LocalMapper(const LocalMapperOptions& options);

  ScanResult process(const LaserScan& scan);

  // The local map in the sensor frame (ROS layout), map_id = sensor id.
  OccupancyGrid map_message(const Time& stamp) const;
  // Fraction of cells whose class (unknown/free/occupied/uncertain) changed since the
  // last mark_published().
  double changed_fraction() const;
  void mark_published();

  const mapping::LogOddsGrid& grid() const { return grid_; }
  uint64_t scans() const { return scans_; }
  uint64_t motion_events() const { return motion_events_; }

 private:
  LocalMapperOptions options_;
  mapping::LogOddsGrid grid_;
  MotionDetector detector_;
  std::vector<mapping::CellState> published_;
  std::vector<uint8_t> moving_;  // scratch: beams of the current scan that moved
  uint64_t scans_ = 0;
  uint64_t motion_events_ = 0;
};

}  // namespace sensornet::sensor_node

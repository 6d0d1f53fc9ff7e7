#pragma once
// Moving-object detection of the original sensor units: a scan point that falls in
// a cell the local map holds as free means something moves in view. To keep wall
// points that land one cell short (range noise) from counting, a point counts only
// if the map is free along its beam for a margin on both sides of it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/mapping/log_odds_grid.hpp"
#include "sensornet/messages/laser_scan.hpp"
#include "sensornet/messages/motion_event.hpp"

namespace sensornet::sensor_node {

struct MotionDetectorOptions {
  double free_probability = 0.2;  // a cell below this occupancy probability is free
  uint32_t min_points = 3;        // fewer moving points than this: no event
  double margin = 0.15;           // m of free map required before and after the point
  double range_cutoff = 5.0;      // m: points beyond are not considered
  void validate() const;
};

class MotionDetector {
 public:
  explicit MotionDetector(const MotionDetectorOptions& options);

  // The moving points of `scan` (taken at `lidar_pose` in the map's frame), as an
  // event in the map's frame, or nothing. Call before inserting the scan. When
  // `moving_beams` is given it is resized to the scan and flags each moving beam.
  std::optional<MotionEvent> detect(const mapping::LogOddsGrid& map, const LaserScan& scan,
                                    const Pose2D& lidar_pose,
                                    std::vector<uint8_t>* moving_beams = nullptr) const;

 private:
  bool free_at(const mapping::LogOddsGrid& map, double x, double y) const;
  MotionDetectorOptions options_;
};

}  // namespace sensornet::sensor_node

#pragma once
// How well a sensor's scan fits the robot's map at the sensor's locked pose: the fraction
// of its returns that land near a robot-map wall, among those that land where the robot
// has looked (returns in ground the robot never saw say nothing either way). A locked
// sensor whose scans stop fitting has been moved, knocked or re-mounted.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/laser_scan.hpp"
#include "sensornet/messages/occupancy_grid.hpp"

namespace sensornet::fusion {

struct ScanFitOptions {
  double wall_distance = 0.15;  // m: a return this close to a robot wall fits
  double range_cutoff = 5.0;    // m: longer returns are too noisy to judge
  int occupied_threshold = 65;
  void validate() const;
};

struct Fit {
  std::size_t judged = 0;  // returns that landed in observed robot-map ground
  std::size_t fitting = 0;
  double fraction() const {
    return judged == 0 ? 0.0 : static_cast<double>(fitting) / static_cast<double>(judged);
  }
};

class ScanFit {
 public:
  ScanFit(const OccupancyGrid& robot_map, const ScanFitOptions& options = {});
  // The scan taken by a lidar at `lidar_pose` in the world.
  Fit fit(const LaserScan& scan, const Pose2D& lidar_pose) const;

 private:
  ScanFitOptions options_;
  double resolution_;
  Pose2D origin_;
  int width_, height_;
  std::vector<uint8_t> cell_;  // 0 unknown, 1 observed, 2 near a wall
};

}  // namespace sensornet::fusion

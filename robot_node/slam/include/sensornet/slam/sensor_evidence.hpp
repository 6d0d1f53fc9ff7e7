#pragma once
// Extra evidence for the filter from the fixed sensors: their local maps, placed at
// the poses fusion_server estimated, score the particles too ("mutual" correction of
// the original system: sensors help the robot, the robot helps the sensors). Only the
// beams that fall where some sensor has looked count, so a particle is neither
// rewarded nor punished for ground no sensor covers.

#include <cstdint>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/slam/particle_map.hpp"

namespace sensornet::slam {

struct PlacedSensorMap {
  OccupancyGrid map;  // in the sensor's frame (ROS layout)
  Pose2D pose;        // the sensor's pose in the world (the robot's map frame)
};

class SensorEvidence {
 public:
  SensorEvidence(const MapModel& model, const std::vector<PlacedSensorMap>& sensors);

  // Tempered log-likelihood of `points` (robot frame) from `pose`, over the points
  // that land in covered cells; 0 when none does.
  double log_likelihood(const std::vector<Point2D>& points, const Pose2D& pose, double z_random,
                        double temperature) const;
  std::size_t sensors() const { return sensors_; }
  std::size_t covered_cells() const { return covered_count_; }

 private:
  bool covered(double x, double y) const {
    return coverage_.get(static_cast<int>(std::floor(x * inv_resolution_)),
                         static_cast<int>(std::floor(y * inv_resolution_))) != 0;
  }
  double inv_resolution_;
  ParticleMap obstacles_;       // world-frame obstacles of all sensor maps, with their field
  CowTiles<uint8_t> coverage_;  // 1 where some sensor observed the cell
  std::size_t sensors_ = 0;
  std::size_t covered_count_ = 0;
};

}  // namespace sensornet::slam

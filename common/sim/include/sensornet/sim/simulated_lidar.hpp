#pragma once
// A simulated lidar: exact ray casting in a World plus the device's noise model.
//
// Conventions (REP 117): a beam that hits nothing within range_max is +infinity (no
// return); a hit closer than range_min is -infinity (too close). Other readings are
// true distance + noise, rounded to the device's range resolution and clamped to
// [range_min, range_max]. The scan is instantaneous: the world (walkers) is frozen at the
// scan's stamp for every beam.
//
// Deterministic: the noise comes from std::mt19937_64 seeded with `seed` and a
// self-contained Box-Muller transform (no std::normal_distribution, whose output is not
// specified by the standard), one draw per beam whether it hits or not. The same seed,
// world, poses and stamps give bit-identical scans.

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/laser_scan.hpp"
#include "sensornet/sim/device_model.hpp"
#include "sensornet/sim/world.hpp"

namespace sensornet::sim {

struct SimulatedLidarOptions {
  std::string sensor_id = "sim";
  std::string frame_id = "laser";
  bool noise = true;  // false: exact distances (still rounded/clamped)
};

// A scan of `model` without readings: header (stamp, frame_id), sensor_id, the device's
// angles, timing (time_increment, scan_time) and range limits, and model.beams ranges of 0.
LaserScan empty_scan(const DeviceModel& model, Time stamp, const std::string& frame_id,
                     const std::string& sensor_id);

class SimulatedLidar {
 public:
  // Throws std::invalid_argument for a null world or an invalid model.
  SimulatedLidar(std::shared_ptr<const World> world, DeviceModel model, uint64_t seed,
                 SimulatedLidarOptions options = {});

  // One scan from `sensor_pose` (world frame) stamped `stamp`; walkers at stamp.seconds().
  LaserScan scan_at(const Pose2D& sensor_pose, Time stamp);

  const DeviceModel& model() const { return model_; }
  const World& world() const { return *world_; }
  void reseed(uint64_t seed) { rng_.seed(seed); }

 private:
  double gaussian();
  // Distance to the walls along each beam from `pose`, cast once per pose: a fixed sensor's
  // walls are the same every scan, and casting them is most of a simulated sensor's CPU.
  const std::vector<double>& walls_from(const Pose2D& pose);

  std::shared_ptr<const World> world_;
  DeviceModel model_;
  SimulatedLidarOptions options_;
  std::mt19937_64 rng_;
  std::optional<Pose2D> walls_pose_;
  std::vector<double> walls_;
};

}  // namespace sensornet::sim

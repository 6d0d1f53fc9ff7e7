#pragma once
// Shared by the fusion and registration tests: the Intel lab world, poses a sensor could stand at,
// and a simulated URG-04LX local map built by sensor_node's own mapper.

#include <memory>
#include <vector>

#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/sensor_node/local_mapper.hpp"
#include "sensornet/sim/simulated_lidar.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::fusion::testing {

inline const char* kIntel = SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz";

inline const OccupancyGrid& intel() {
  static const OccupancyGrid g = worlds::map_carmen_log(kIntel);
  return g;
}

inline std::shared_ptr<sim::World> intel_world() {
  static const auto w = std::make_shared<sim::World>(intel());
  return w;
}

// Poses the robot really stood at (so in free space), spread over the log.
inline std::vector<Pose2D> trajectory_poses(std::size_t count) {
  std::vector<Pose2D> all;
  logs::CarmenReader reader(kIntel);
  while (auto r = reader.next_scan()) all.push_back(r->pose);
  std::vector<Pose2D> out;
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(all[(2 * i + 1) * all.size() / (2 * count)]);
  return out;
}

inline std::vector<LaserScan> sensor_scans(const std::shared_ptr<sim::World>& world,
                                           const Pose2D& pose, uint64_t seed, int scans,
                                           const std::string& id = "s", double t0 = 100.0) {
  sim::SimulatedLidar lidar(world, sim::DeviceModel::urg_04lx_ug01(), seed, {.sensor_id = id});
  std::vector<LaserScan> out;
  for (int i = 0; i < scans; ++i)
    out.push_back(lidar.scan_at(pose, Time::from_seconds(t0 + 0.1 * i)));
  return out;
}

inline OccupancyGrid local_map(const std::shared_ptr<sim::World>& world, const Pose2D& pose,
                               uint64_t seed, int scans = 30, const std::string& id = "s") {
  sensor_node::LocalMapperOptions o;
  o.sensor_id = id;
  sensor_node::LocalMapper mapper(o);
  for (const LaserScan& s : sensor_scans(world, pose, seed, scans, id)) mapper.process(s);
  return mapper.map_message(Time{});
}

}  // namespace sensornet::fusion::testing

// Placed sensor maps as extra evidence: a scan agrees with them at the true pose
// and not at a wrong one; ground no sensor covers counts for nothing.

#include "sensornet/slam/sensor_evidence.hpp"

#include <gtest/gtest.h>

#include "sensornet/sensor_node/local_mapper.hpp"
#include "sensornet/sim/simulated_lidar.hpp"
#include "sensornet/slam/scan_preprocess.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::slam {
namespace {

TEST(SensorEvidence, ScoresTheTruePoseAboveAWrongOne) {
  auto world = worlds::world_from_carmen(SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz");
  // A fixed URG-04LX in the corridor, mapped by the sensor's own pipeline.
  const Pose2D sensor{0.6, 0.0, 0.0};
  sim::SimulatedLidar urg(world, sim::DeviceModel::urg_04lx_ug01(), 2, {});
  sensor_node::LocalMapperOptions lo;
  lo.sensor_id = "s0";
  sensor_node::LocalMapper mapper(lo);
  for (int i = 0; i < 30; ++i) mapper.process(urg.scan_at(sensor, Time::from_seconds(1 + 0.1 * i)));
  const SensorEvidence evidence(MapModel{}, {{mapper.map_message(Time{}), sensor}});
  EXPECT_EQ(evidence.sensors(), 1U);
  EXPECT_GT(evidence.covered_cells(), 2000U);

  // The robot's scan 1.5 m further down the corridor.
  const Pose2D robot{2.1, 0.1, 0.05};
  sim::SimulatedLidar utm(world, sim::DeviceModel::utm_30lx(), 3, {});
  const ProcessedScan scan = preprocess(utm.scan_at(robot, Time::from_seconds(5)), {});
  const double at_truth = evidence.log_likelihood(scan.match_points, robot, 0.05, 1.0);
  const double shifted =
      evidence.log_likelihood(scan.match_points, {robot.x + 0.3, robot.y, robot.theta}, 0.05, 1.0);
  const double turned =
      evidence.log_likelihood(scan.match_points, {robot.x, robot.y, robot.theta + 0.1}, 0.05, 1.0);
  EXPECT_GT(at_truth, shifted + 10.0);
  EXPECT_GT(at_truth, turned + 10.0);
  // Far away, where no sensor looked, nothing is said either way.
  EXPECT_EQ(evidence.log_likelihood(scan.match_points, {robot.x + 30, robot.y + 30, 0}, 0.05, 1.0),
            0.0);
}

}  // namespace
}  // namespace sensornet::slam

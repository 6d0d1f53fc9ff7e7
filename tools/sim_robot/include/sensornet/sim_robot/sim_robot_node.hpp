#pragma once
// The sensornet-sim-robot application: a SimulatedRobot whose odometry and scans go
// out over DDS (topics::kRobotOdometry, topics::kRobotScan), with its NodeStatus
// (role "robot-sim") on topics::kStatus. A thin shell over SimulatedRobot.

#include <atomic>
#include <chrono>
#include <memory>

#include "sensornet/dds/participant.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/sim_robot/sim_robot_options.hpp"

namespace sensornet::sim_robot {

// The library options the node runs with: the world built from world.carmen, the path
// (trajectory stamps shifted so that it starts at `now` when options.wall_stamps).
robot_sim::SimRobotOptions robot_options(const SimRobotNodeOptions& options,
                                         std::shared_ptr<const sim::World> world, Time now);

class SimRobotNode {
 public:
  // Builds the world (seconds for a large log) and the DDS participant.
  explicit SimRobotNode(const SimRobotNodeOptions& options);

  // Waits for a scan reader (options.wait_for_reader), then drives the whole path, or
  // until `stop` is set. Returns true when the path was completed.
  bool run(const std::atomic<bool>& stop);

 private:
  void publish_status(HealthLevel health, const std::string& last_error);

  SimRobotNodeOptions options_;
  std::shared_ptr<const sim::World> world_;
  dds::Participant participant_;
  dds::Writer<Odometry> odom_writer_;
  dds::Writer<LaserScan> scan_writer_;
  dds::Writer<NodeStatus> status_writer_;
  std::unique_ptr<robot_sim::SimulatedRobot> robot_;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace sensornet::sim_robot

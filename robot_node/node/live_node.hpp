#pragma once
// robot_node's live mode: odometry and scans from DDS into RobotCore; pose, path, map and
// status out. A thin DDS shell: the logic is RobotCore's, shared with the run over a
// recording.

#include <atomic>
#include <chrono>
#include <optional>

#include "sensornet/dds/participant.hpp"
#include "sensornet/robot_node/robot_core.hpp"
#include "sensornet/robot_node/robot_node_options.hpp"

namespace sensornet::robot_node {

class LiveNode {
 public:
  explicit LiveNode(const RobotNodeOptions& options);
  void run(const std::atomic<bool>& stop);

 private:
  double now() const;  // s since start (the core's clock)
  void publish(const RobotOutputs& out);

  RobotNodeOptions options_;
  dds::Participant participant_;
  std::chrono::steady_clock::time_point started_;
  RobotCore core_;
  dds::Reader<Odometry> odom_reader_;
  dds::Reader<LaserScan> scan_reader_;
  std::optional<dds::Reader<SensorPoseEstimate>> estimate_reader_;
  std::optional<dds::Reader<OccupancyGrid>> sensor_map_reader_;
  dds::Writer<RobotPose> pose_writer_;
  dds::Writer<Trajectory> trajectory_writer_;
  dds::Writer<OccupancyGrid> map_writer_;
  dds::Writer<NodeStatus> status_writer_;
  // With the back end on (backend.enabled): for map joining in fusion_server.
  std::optional<dds::Writer<RobotGraph>> graph_writer_;
  std::optional<dds::Writer<OccupancyGrid>> submap_writer_;
};

}  // namespace sensornet::robot_node

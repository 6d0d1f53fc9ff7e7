#pragma once
// robot_node's live mode: odometry and scans from DDS into FastSLAM; pose, path, map
// and status out. A thin shell over slam::FastSlam.

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <optional>
#include <string>

#include "fastslam.hpp"
#include "odometry_buffer.hpp"
#include "robot_node_options.hpp"
#include "sensornet/dds/participant.hpp"

namespace sensornet::robot_node {

class LiveNode {
 public:
  explicit LiveNode(const RobotNodeOptions& options);
  void run(const std::atomic<bool>& stop);

 private:
  void on_odometry(const Odometry& odom);
  void on_scan(const LaserScan& scan);
  void process_ready_scans();
  void publish(bool force);
  void rebuild_sensor_evidence();

  RobotNodeOptions options_;
  slam::FastSlam slam_;
  OdometryBuffer odometry_;
  std::deque<LaserScan> pending_;  // scans waiting for odometry to cover them
  dds::Participant participant_;
  dds::Reader<Odometry> odom_reader_;
  dds::Reader<LaserScan> scan_reader_;
  std::optional<dds::Reader<SensorPoseEstimate>> estimate_reader_;
  std::optional<dds::Reader<OccupancyGrid>> sensor_map_reader_;
  std::map<std::string, SensorPoseEstimate> estimates_;
  std::map<std::string, OccupancyGrid> sensor_maps_;
  bool evidence_dirty_ = false;
  std::chrono::steady_clock::time_point next_evidence_;
  dds::Writer<RobotPose> pose_writer_;
  dds::Writer<Trajectory> trajectory_writer_;
  dds::Writer<OccupancyGrid> map_writer_;
  dds::Writer<NodeStatus> status_writer_;
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point next_map_;
  std::chrono::steady_clock::time_point next_trajectory_;
  std::chrono::steady_clock::time_point next_status_;
  std::chrono::steady_clock::time_point next_pose_;
  uint64_t scans_dropped_ = 0;
  uint64_t maps_published_ = 0;
  uint64_t last_steps_published_ = 0;
};

}  // namespace sensornet::robot_node

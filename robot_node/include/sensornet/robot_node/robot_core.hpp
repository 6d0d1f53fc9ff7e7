#pragma once
// robot_node's logic without DDS: odometry and scans in, FastSLAM, and what to publish when.
// The live node (DDS, the steady clock) and the run over a recording (MCAP, log time) both
// drive this one class, so the two cannot drift apart.
//
// Scans are held until odometry covers their last beam (odometry is reliable, scans best
// effort: a scan may come before the odometry that brackets it), then placed by
// interpolated odometry, motion-corrected beam by beam, and fed to FastSLAM. The pose and
// the status are due on the caller's clock, the map and the path on the scans' stamps
// (LiveOptions' rates).

#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/messages/messages.hpp"
#include "sensornet/robot_node/odometry_buffer.hpp"
#include "sensornet/robot_node/robot_node_options.hpp"
#include "sensornet/robot_node/slam_pipeline.hpp"
#include "sensornet/slam/fastslam.hpp"
#include "sensornet/validation/odometry_gate.hpp"
#include "sensornet/validation/rejection_log.hpp"

namespace sensornet::robot_node {

// What is due for publishing; each is absent when not due.
struct RobotOutputs {
  std::optional<RobotPose> pose;
  std::optional<Trajectory> trajectory;
  std::optional<OccupancyGrid> map;
  std::optional<NodeStatus> status;
  // With the back end on, for map joining: the submaps finished since the last outputs (each
  // once, oldest first, map_id and frame "<robot_id>/submap/<node>", in that node's frame),
  // then the pose graph, whose submap_nodes include them.
  std::vector<OccupancyGrid> submaps;
  std::optional<RobotGraph> graph;
};

class RobotCore {
 public:
  // `vendor`: what the status names as the transport ("fastdds", "cyclonedds", "offline").
  // `now`: the caller's clock (s) at start; uptime, the pose's and the status's periods are
  // measured on it.
  RobotCore(const RobotNodeOptions& options, std::string vendor, double now);

  // Every input is checked first (validation/, options.input): a malformed one, or an
  // odometry step no robot can make, is counted per reason (rejections()) and dropped.
  // Odometry of another robot is ignored.
  void on_odometry(const Odometry& odom);
  void on_scan(const LaserScan& scan);
  // Used when slam.use_sensor_maps: fusion_server's estimates and the sensors' maps.
  void on_sensor_estimate(const SensorPoseEstimate& estimate);
  void on_sensor_map(const OccupancyGrid& map);

  // Rebuilds the sensor evidence when due, feeds FastSLAM the scans odometry now covers (at
  // most `max_scans`: the live node returns to its DDS queues in between, so a burst it
  // cannot keep up with waits here rather than overflowing them), and returns what is due
  // for publishing, stamped `stamp`.
  RobotOutputs tick(double now, const Time& stamp,
                    std::size_t max_scans = std::numeric_limits<std::size_t>::max());
  // Everything, due or not (at the end of a run).
  RobotOutputs finish(double now, const Time& stamp);
  std::size_t pending_scans() const { return pending_.size(); }

  const SlamPipeline& pipeline() const { return slam_; }
  uint64_t scans_dropped() const { return scans_dropped_; }
  uint64_t odometry_out_of_order() const { return odometry_.dropped(); }
  uint64_t maps_published() const { return maps_published_; }
  const validation::RejectionLog& rejections() const { return rejections_; }
  uint64_t odometry_resets() const { return odometry_gate_.resets(); }
  const RobotNodeOptions& options() const { return options_; }

 private:
  void process_ready_scans(std::size_t max_scans);
  void rebuild_sensor_evidence();
  RobotOutputs due(double now, const Time& stamp, bool force);
  // Something with `revision_sent` and due at `next` on the scans' clock (rate_hz) is due.
  bool due_on_scans(double data_time, double next, double rate_hz, uint64_t revision_sent) const;
  bool map_due(double data_time) const;
  bool trajectory_due(double data_time) const;
  void add_graph_outputs(RobotOutputs& out, const Time& stamp, bool force);

  RobotNodeOptions options_;
  std::string vendor_;
  SlamPipeline slam_;
  OdometryBuffer odometry_;
  validation::OdometryGate odometry_gate_;
  validation::RejectionLog rejections_;
  std::deque<LaserScan> pending_;  // scans waiting for odometry to cover them
  std::map<std::string, SensorPoseEstimate> estimates_;
  std::map<std::string, OccupancyGrid> sensor_maps_;
  bool evidence_dirty_ = false;
  double started_;
  double next_evidence_;
  // The map and the path are due on the scans' clock, not the caller's: a replay at any
  // pace, or a node working off a backlog, publishes the maps a live run would (the map
  // after the first scan past each period), so what fusion_server registers on does not
  // depend on the pace.
  double last_scan_time_ = 0.0;
  double next_map_ = -std::numeric_limits<double>::infinity();
  double next_trajectory_ = -std::numeric_limits<double>::infinity();
  double next_status_;
  double next_pose_;
  uint64_t last_revision_published_ = 0;   // SlamPipeline::revision() of the last map sent
  uint64_t last_revision_trajectory_ = 0;  // ... and of the last path
  uint64_t scans_dropped_ = 0;
  uint64_t maps_published_ = 0;
  int64_t last_map_stamp_ns_ = 0;  // header stamp of the last map sent
  Time last_scan_stamp_;
  std::size_t submaps_published_ = 0;
  // The graph is due on the scans' clock too, after an optimisation or a submap it has not
  // carried yet (SIZE_MAX: none sent).
  double next_graph_ = -std::numeric_limits<double>::infinity();
  std::size_t graph_optimizations_ = std::numeric_limits<std::size_t>::max();
  std::size_t graph_submaps_ = 0;
};

}  // namespace sensornet::robot_node

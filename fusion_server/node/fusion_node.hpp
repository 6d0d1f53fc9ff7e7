#pragma once
// fusion_server's DDS shell: sensor maps, scans, motion and status plus the robot's map
// in; sensor pose estimates, the global map and status out. The logic is FusionDriver's
// (shared with the run over recordings), the brain fusion::FusionCore.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <optional>

#include "sensornet/dds/participant.hpp"
#include "sensornet/fusion_server/fusion_driver.hpp"
#include "sensornet/fusion_server/fusion_server_options.hpp"
#include "sensornet/fusion_server/newest_by_key.hpp"
#include "sensornet/validation/log_safe.hpp"

namespace sensornet::fusion_server {

class FusionNode {
 public:
  explicit FusionNode(const FusionServerOptions& options);
  void run(const std::atomic<bool>& stop);

 private:
  double now() const;  // s since start (the core's clock)
  void publish(const FusionOutputs& out);
  // On the vendor's thread: logs the first status of each node as it arrives, before any
  // queue or registration step can delay it (how long discovery itself took: bench/scale).
  void note_discovered(const NodeStatus& status, uint64_t publisher);
  // Local maps are each sensor's latest state: kept newest-per-sensor as they arrive (on the
  // vendor's thread) and handed to the driver between steps, so that a long registration
  // step, with hundreds of sensors, drops no sensor's map (a bounded queue of all sensors'
  // maps would push out the oldest, a whole sensor's).
  void keep_local_map(dds::Sample<OccupancyGrid>&& sample);
  void take_local_maps();

  FusionServerOptions options_;
  dds::Participant participant_;
  std::chrono::steady_clock::time_point started_;
  FusionDriver driver_;
  dds::Reader<OccupancyGrid> sensor_map_reader_;
  static constexpr std::size_t kMaxPendingMaps = 4096;
  NewestByKey<dds::Sample<OccupancyGrid>> pending_maps_{kMaxPendingMaps};
  std::atomic<bool> maps_overflow_logged_{false};
  dds::Reader<LaserScan> scan_reader_;
  dds::Reader<MotionEvent> motion_reader_;
  dds::Reader<NodeStatus> status_reader_;
  dds::Reader<NodeStatus> discovery_reader_;
  std::mutex discovered_mutex_;
  validation::FirstSeen discovered_;
  dds::Reader<OccupancyGrid> robot_map_reader_;
  // fusion.joining only: the back end's graph and submaps (a late joiner receives every
  // finished submap at once: hundreds of ~100 kB grids).
  std::optional<dds::Reader<RobotGraph>> robot_graph_reader_;
  std::optional<dds::Reader<OccupancyGrid>> robot_submap_reader_;
  dds::Writer<SensorPoseEstimate> estimate_writer_;
  dds::Writer<OccupancyGrid> global_map_writer_;
  dds::Writer<NodeStatus> status_writer_;
};

}  // namespace sensornet::fusion_server

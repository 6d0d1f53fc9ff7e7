#pragma once
// fusion_server's DDS shell: sensor maps, scans, motion and status plus the robot's map
// in; sensor pose estimates, the global map and status out. Everything else is
// fusion::FusionCore.

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "fusion_server_options.hpp"
#include "sensornet/dds/participant.hpp"
#include "sensornet/fusion/fusion_core.hpp"

namespace sensornet::fusion_server {

class FusionNode {
 public:
  explicit FusionNode(const FusionServerOptions& options);
  void run(const std::atomic<bool>& stop);

 private:
  double now() const;  // s since start (the core's clock)
  void step();
  void publish_global_map();
  void publish_status(bool force);
  void save(bool force);
  void guarded(const char* what, const std::string& from, const std::function<void()>& f);

  FusionServerOptions options_;
  fusion::FusionCore core_;
  dds::Participant participant_;
  dds::Reader<OccupancyGrid> sensor_map_reader_;
  dds::Reader<LaserScan> scan_reader_;
  dds::Reader<MotionEvent> motion_reader_;
  dds::Reader<NodeStatus> status_reader_;
  dds::Reader<OccupancyGrid> robot_map_reader_;
  dds::Writer<SensorPoseEstimate> estimate_writer_;
  dds::Writer<OccupancyGrid> global_map_writer_;
  dds::Writer<NodeStatus> status_writer_;
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point next_step_, next_map_, next_status_, next_save_;
  uint64_t robot_maps_ = 0, global_maps_ = 0, estimates_published_ = 0, rejected_inputs_ = 0;
  uint64_t map_version_published_ = 0;
  bool state_dirty_ = false;
  std::string last_error_;
};

}  // namespace sensornet::fusion_server

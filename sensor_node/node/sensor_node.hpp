#pragma once
// The sensor_node application: reads its lidar, keeps its local map, and publishes
// scans, the map, motion events and its status. A thin shell: the mapping is
// LocalMapper's, the transport the DDS layer's.

#include <atomic>
#include <chrono>
#include <memory>

#include "sensornet/dds/participant.hpp"
#include "sensornet/lidar/lidar_source.hpp"
#include "sensornet/sensor_node/local_mapper.hpp"
#include "sensornet/sensor_node/sensor_node_options.hpp"
#include "sensornet/validation/rejection_log.hpp"

namespace sensornet::sensor_node {

LocalMapperOptions mapper_options(const SensorNodeOptions& options);

class SensorNode {
 public:
  SensorNode(const SensorNodeOptions& options, std::unique_ptr<lidar::LidarSource> source);

  // Runs until `stop` is set or a finite source is exhausted; publishes the final
  // map before returning.
  void run(const std::atomic<bool>& stop);

 private:
  void publish_map(const Time& stamp);
  void publish_status(const Time& stamp);

  SensorNodeOptions options_;
  std::unique_ptr<lidar::LidarSource> source_;
  LocalMapper mapper_;
  dds::Participant participant_;
  dds::Writer<LaserScan> scan_writer_;
  dds::Writer<OccupancyGrid> map_writer_;
  dds::Writer<MotionEvent> motion_writer_;
  dds::Writer<NodeStatus> status_writer_;
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point last_scan_;
  uint64_t maps_published_ = 0;
  uint64_t invalid_beams_ = 0;
  uint64_t no_return_beams_ = 0;
  validation::RejectionLog rejections_;  // scans of the device malformed beyond its beams
};

}  // namespace sensornet::sensor_node

#pragma once
// The visualisation channels of docs/foxglove.md out of a stream of sensornet messages, in
// the order they were recorded: each raw message gives the ROS 2 messages made from it
// (none for the topics that have no picture), written at its log time. The transforms
// need memory (the newest odometry, the frames already given a static transform), hence a
// class. No DDS.

#include <cstdint>
#include <deque>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "sensornet/messages/messages.hpp"
#include "sensornet/viz/ros_messages.hpp"
#include "sensornet/viz/ros_schemas.hpp"

namespace sensornet::viz {

struct VizMessage {
  std::string topic;
  const RosSchema* schema = nullptr;
  std::vector<uint8_t> bytes;
};

struct VizConverterOptions {
  std::string map_frame = "map";
  std::string odom_frame = "odom";  // when the odometry names none
  std::string base_frame = "base_link";
};

class VizConverter {
 public:
  explicit VizConverter(VizConverterOptions options = {});

  // `topic`: the sensornet topic the message came on (dds/topics.hpp).
  std::vector<VizMessage> on(std::string_view topic, const OccupancyGrid& m);
  std::vector<VizMessage> on(std::string_view topic, const LaserScan& m);
  std::vector<VizMessage> on(std::string_view topic, const Trajectory& m);
  std::vector<VizMessage> on(std::string_view topic, const SensorPoseEstimate& m);
  std::vector<VizMessage> on(std::string_view topic, const RobotPose& m);
  std::vector<VizMessage> on(std::string_view topic, const Odometry& m);
  // Status, motion, graphs: nothing to draw.
  template <class M>
  std::vector<VizMessage> on(std::string_view, const M&) {
    return {};
  }

 private:
  // A static transform parent -> frame (identity) the first time `frame` is seen under a
  // parent it is not.
  void static_frame(const Time& stamp, const std::string& parent, const std::string& frame,
                    std::vector<VizMessage>& out);

  VizConverterOptions options_;
  // The newest odometry, a few seconds of it: a robot pose is stamped with its scan's time,
  // and published after odometry newer than that.
  std::deque<Odometry> odometry_;
  std::set<std::string> static_frames_;
};

}  // namespace sensornet::viz

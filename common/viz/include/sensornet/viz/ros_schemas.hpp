#pragma once
// The ros2msg schemas of the visualisation channels: each type's .msg text followed by every
// type it uses, each after a line of 80 '=' and "MSG: pkg/Type" (the layout of ROS 2 bags and
// of Foxglove's own recordings, which its 3D panel keys on by `name`).

#include <string>
#include <string_view>

namespace sensornet::viz {

struct RosSchema {
  std::string_view name;  // e.g. "nav_msgs/msg/OccupancyGrid"
  std::string text;
};

inline constexpr std::string_view kRos2MsgEncoding = "ros2msg";
inline constexpr std::string_view kCdrEncoding = "cdr";

const RosSchema& occupancy_grid_schema();
const RosSchema& laser_scan_schema();
const RosSchema& path_schema();
const RosSchema& pose_with_covariance_stamped_schema();
const RosSchema& odometry_schema();
const RosSchema& tf_message_schema();
const RosSchema& scene_update_schema();

}  // namespace sensornet::viz

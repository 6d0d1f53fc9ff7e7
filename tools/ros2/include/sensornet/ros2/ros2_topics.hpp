#pragma once
// How sensornet's visualisation messages (common/viz, docs/foxglove.md) go onto DDS as ROS 2
// publishes them (docs/ros2.md): topic "/map" is DDS topic "rt/map", type
// "nav_msgs/msg/OccupancyGrid" is registered as "nav_msgs::msg::dds_::OccupancyGrid_", and each
// topic has the QoS a ROS 2 publisher of it would offer. No DDS library.

#include <string>
#include <string_view>

#include "sensornet/dds/qos.hpp"

namespace sensornet::ros2 {

// A topic of common/viz as a legal ROS 2 name: ROS allows letters, digits, '_' and '/', and no
// token starting with a digit, so "/sensors/e-room-s/scan" becomes "/sensors/e_room_s/scan" and
// "/sensors/3/scan" "/sensors/_3/scan". (Two ids that differ only there would share topics:
// sensor ids are the integrator's to choose, and docs/ros2.md says so.)
std::string ros_topic_name(std::string_view topic);

// "/map" -> "rt/map" (ROS 2's prefix for topics; a name without '/' gets one).
std::string dds_topic_name(std::string_view ros_topic);

// "pkg/msg/Type" -> "pkg::msg::dds_::Type_". Throws std::invalid_argument for another shape.
std::string dds_type_name(std::string_view ros_type);

// The QoS a ROS 2 publisher of `ros_topic` offers:
//  - scans: best effort, volatile, keep last 5 (rclcpp's SensorDataQoS);
//  - /tf: reliable, volatile, keep last 100 (tf2's);
//  - /tf_static: reliable, transient local, keep last 100 (each frame's transform is its own
//    message here, so a late reader needs more than the newest one);
//  - /odom: reliable, volatile, keep last 10 (rclcpp's default);
//  - maps, the path, the sensors' poses: reliable, transient local, keep last 1 (map_server's
//    "latched" maps), which ROS's default (volatile) readers match too.
dds::QosSettings ros_qos(std::string_view ros_topic);

}  // namespace sensornet::ros2

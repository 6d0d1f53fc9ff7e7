#include "sensornet/ros2/ros2_topics.hpp"

#include <stdexcept>

namespace sensornet::ros2 {
std::string ros_topic_name(std::string_view topic) {
  std::string out;
  bool token_start = true;
  for (const char c : topic) {
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (c == '/') {
      if (!out.empty() && out.back() == '/') continue;  // no empty token
      out += '/';
      token_start = true;
      continue;
    }
    if (token_start && c >= '0' && c <= '9') out += '_';
    out += alnum || c == '_' ? c : '_';
    token_start = false;
  }
  if (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

std::string dds_topic_name(std::string_view ros_topic) {
  return std::string(ros_topic.starts_with('/') ? "rt" : "rt/") + std::string(ros_topic);
}

std::string dds_type_name(std::string_view ros_type) {
  const auto first = ros_type.find('/');
  const auto last = ros_type.rfind('/');
  if (first == std::string_view::npos || first == last || first == 0 ||
      last + 1 == ros_type.size() || ros_type.substr(first, last - first + 1) != "/msg/") {
    throw std::invalid_argument("ros2: '" + std::string(ros_type) +
                                "' is not a ROS 2 message type name (pkg/msg/Type)");
  }
  return std::string(ros_type.substr(0, first)) +
         "::msg::dds_::" + std::string(ros_type.substr(last + 1)) + "_";
}

dds::QosSettings ros_qos(std::string_view ros_topic) {
  dds::QosSettings q;
  q.reliable = true;
  q.transient_local = false;
  q.depth = 10;
  if (ros_topic.ends_with("/scan")) {
    q.reliable = false;
    q.depth = 5;
  } else if (ros_topic == "/tf") {
    q.depth = 100;
  } else if (ros_topic == "/tf_static") {
    q.transient_local = true;
    q.depth = 100;
  } else if (ros_topic != "/odom") {
    q.transient_local = true;
    q.depth = 1;
  }
  return q;
}

}  // namespace sensornet::ros2

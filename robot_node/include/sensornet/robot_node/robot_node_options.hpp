#pragma once
// robot_node's configuration, read once from YAML (deploy/config/robot.yaml documents
// every key and its default).

#include <filesystem>
#include <string>
#include <vector>

#include "sensornet/config/dds_section.hpp"
#include "sensornet/slam/fastslam.hpp"

namespace sensornet::robot_node {

struct LiveOptions {
  std::string robot_id = "robot";
  config::DdsSection dds;
  double map_rate_hz = 1.0;  // at most
  double pose_rate_hz = 10.0;
  double trajectory_rate_hz = 1.0;
  double status_rate_hz = 1.0;
};

struct RobotNodeOptions {
  std::string log_level = "info";
  slam::FastSlamOptions slam;
  LiveOptions live;
};

// Throws config::ConfigError naming the file and the key.
RobotNodeOptions load_robot_node_options(const std::filesystem::path& file);
RobotNodeOptions parse_robot_node_options(const std::string& yaml, const std::string& source_name);

}  // namespace sensornet::robot_node

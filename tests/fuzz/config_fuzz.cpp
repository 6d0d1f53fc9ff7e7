// The config loader on arbitrary YAML text (the input): ConfigNode (common/config) read through
// the shared checks, then the three nodes' options parsers (sensor_node, robot_node,
// fusion_server). Each either returns or throws config::ConfigError naming the key; nothing
// else may escape.

#include <cstdint>
#include <string>
#include <vector>

#include "sensornet/config/checks.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/config/dds_section.hpp"
#include "sensornet/fusion_server/fusion_server_options.hpp"
#include "sensornet/robot_node/robot_node_options.hpp"
#include "sensornet/sensor_node/sensor_node_options.hpp"

namespace config = sensornet::config;

namespace {

// Every kind of read on the keys a seed names, at two levels.
void walk(const config::ConfigNode& node, int depth) {
  const std::vector<std::string> keys = {"a", "b", "node_id", "map", "pose", "path", "list"};
  for (const std::string& key : keys) {
    try {
      (void)node.get<double>(key, 0.0, config::positive);
    } catch (const config::ConfigError&) {
    }
    try {
      (void)node.get<int>(key, 0, config::int_range(-5, 5));
    } catch (const config::ConfigError&) {
    }
    try {
      (void)node.get<std::string>(key, "", config::one_of({"x", "y"}));
    } catch (const config::ConfigError&) {
    }
    try {
      (void)node.get<bool>(key, false);
    } catch (const config::ConfigError&) {
    }
    try {
      (void)node.get<std::vector<double>>(key, {});
    } catch (const config::ConfigError&) {
    }
    try {
      (void)config::read_pose(node, key, {});
    } catch (const config::ConfigError&) {
    }
    try {
      (void)config::read_path(node, key, "base");
    } catch (const config::ConfigError&) {
    }
    try {
      const config::ConfigNode child = node[key];
      if (child.is_sequence()) {
        for (std::size_t i = 0; i < child.size() && i < 8; ++i) {
          try {
            (void)child.at(i).as<double>(config::finite);
          } catch (const config::ConfigError&) {
          }
          if (depth < 2) walk(child.at(i), depth + 1);
        }
      } else if (depth < 2) {
        walk(child, depth + 1);
      }
    } catch (const config::ConfigError&) {
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const config::ConfigNode root = config::ConfigNode::load_string(text, "fuzz.yaml");
    walk(root, 0);
    (void)config::read_dds_section(root);
    root.reject_unknown();
  } catch (const config::ConfigError&) {
  }
  try {
    (void)sensornet::sensor_node::parse_sensor_node_options(text, "sensor.yaml", "base");
  } catch (const config::ConfigError&) {
  }
  try {
    (void)sensornet::robot_node::parse_robot_node_options(text, "robot.yaml");
  } catch (const config::ConfigError&) {
  }
  try {
    (void)sensornet::fusion_server::parse_fusion_server_options(text, "fusion.yaml");
  } catch (const config::ConfigError&) {
  }
  return 0;
}

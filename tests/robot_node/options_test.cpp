// robot_node configuration: the shipped files load with the documented defaults, the
// back end's keys are read, and a bad value is an error naming the file and the key.

#include <gtest/gtest.h>

#include <string>

#include "sensornet/config/config_node.hpp"
#include "sensornet/robot_node/robot_node_options.hpp"

namespace sensornet::robot_node {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    (void)parse_robot_node_options(yaml, "test.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotNodeOptions, ShippedConfigHasTheHeaderDefaults) {
  const RobotNodeOptions o =
      load_robot_node_options(std::string(SENSORNET_CONFIG_DIR) + "/robot.yaml");
  const BackendSection defaults;
  EXPECT_EQ(o.backend.enabled, defaults.enabled);
  EXPECT_EQ(o.backend.input, defaults.input);
  EXPECT_EQ(o.backend.run_front_end, defaults.run_front_end);
  EXPECT_DOUBLE_EQ(o.backend.options.node_travel, defaults.options.node_travel);
  EXPECT_DOUBLE_EQ(o.backend.options.optimize_every_travel, defaults.options.optimize_every_travel);
  EXPECT_EQ(o.backend.options.optimize_every_closures, defaults.options.optimize_every_closures);
  EXPECT_DOUBLE_EQ(o.publish.graph_period, PublishOptions{}.graph_period);
  EXPECT_EQ(o.input.max_graph_nodes, validation::InputBounds{}.max_graph_nodes);
}

TEST(RobotNodeOptions, GraphPeriodIsReadAndChecked) {
  EXPECT_DOUBLE_EQ(
      parse_robot_node_options("publish: {graph_period: 0.5}\n", "t.yaml").publish.graph_period,
      0.5);
  for (const char* yaml : {"publish: {graph_period: -1}\n", "publish: {graph_period: .nan}\n",
                           "publish: {graph_periode: 1}\n"}) {
    SCOPED_TRACE(yaml);
    const std::string e = error_of(yaml);
    EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
    EXPECT_NE(e.find("publish.graph_period"), std::string::npos) << e;
  }
}

TEST(RobotNodeOptions, BackendKeysAreRead) {
  const RobotNodeOptions o = parse_robot_node_options(
      "backend:\n  enabled: true\n  input: front_end\n  run_front_end: true\n"
      "  node_travel: 0\n  optimize_every_travel: 2.5\n",
      "t.yaml");
  EXPECT_TRUE(o.backend.enabled);
  EXPECT_EQ(o.backend.input, BackendInput::kFrontEnd);
  EXPECT_TRUE(o.backend.run_front_end);
  EXPECT_DOUBLE_EQ(o.backend.options.node_travel, 0.0);
  EXPECT_DOUBLE_EQ(o.backend.options.optimize_every_travel, 2.5);
}

TEST(RobotNodeOptions, BadBackendValuesAreNamed) {
  for (const auto& [yaml, key] : {
           std::pair{"backend: {input: particles}\n", "backend.input"},
           std::pair{"backend: {run_front_end: maybe}\n", "backend.run_front_end"},
           std::pair{"backend: {node_travel: -0.1}\n", "backend.node_travel"},
           std::pair{"backend: {optimize_every_travel: .nan}\n", "backend.optimize_every_travel"},
           std::pair{"backend: {enabled: 2}\n", "backend.enabled"},
           std::pair{"backend: {node_travell: 0.2}\n", "backend.node_travell"},
       }) {
    SCOPED_TRACE(yaml);
    const std::string e = error_of(yaml);
    EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
    EXPECT_NE(e.find(key), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace sensornet::robot_node

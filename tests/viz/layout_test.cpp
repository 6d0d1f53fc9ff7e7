// deploy/foxglove/sensornet.json, the layout the demo tells users to open: a tree of panels
// that all exist, the 3D panel on the converter's map frame, and every channel the demo's
// run makes (its sensors from deploy/lib/topology.sh) listed in it and nothing else.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sensornet/dds/topics.hpp"
#include "sensornet/viz/viz_converter.hpp"

namespace sensornet::viz {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void panels_of(const nlohmann::json& node, std::set<std::string>& out) {
  if (node.is_string()) {
    out.insert(node.get<std::string>());
    return;
  }
  ASSERT_TRUE(node.is_object()) << node.dump();
  panels_of(node.at("first"), out);
  panels_of(node.at("second"), out);
}

// The demo's sensor ids: the first field of each line of SN_SENSORS_ALL.
std::vector<std::string> demo_sensors() {
  const std::string text = read(SENSORNET_SOURCE_DIR "/deploy/lib/topology.sh");
  const auto start = text.find("SN_SENSORS_ALL=\"");
  const auto end = text.find('"', start + 16);
  std::istringstream lines(text.substr(start + 16, end - start - 16));
  std::vector<std::string> ids;
  for (std::string line; std::getline(lines, line);) ids.push_back(line.substr(0, line.find(' ')));
  return ids;
}

TEST(FoxgloveLayout, ListsEveryChannelTheDemoMakesOnTheMapFrame) {
  const auto layout =
      nlohmann::json::parse(read(SENSORNET_SOURCE_DIR "/deploy/foxglove/sensornet.json"));
  std::set<std::string> used, defined;
  panels_of(layout.at("layout"), used);
  for (const auto& [id, config] : layout.at("configById").items()) defined.insert(id);
  EXPECT_EQ(used, defined);
  const auto& three_d = layout.at("configById").at("3D!sensornet");
  EXPECT_EQ(three_d.at("followTf"), VizConverterOptions{}.map_frame);

  // What the converter makes of a demo run's topics.
  VizConverter v;
  std::set<std::string> made;
  auto take = [&](const std::vector<VizMessage>& out) {
    for (const auto& m : out)
      if (m.topic != "/tf" && m.topic != "/tf_static") made.insert(m.topic);
  };
  const std::vector<std::string> ids = demo_sensors();
  ASSERT_EQ(ids.size(), 8U);
  for (const std::string& id : ids) {
    OccupancyGrid local;
    local.map_id = id;
    LaserScan scan;
    scan.sensor_id = id;
    SensorPoseEstimate e;
    e.sensor_id = id;
    e.state = RegistrationState::kLocked;
    take(v.on(topics::kSensorMap.name, local));
    take(v.on(topics::kSensorScan.name, scan));
    take(v.on(topics::kSensorPose.name, e));
  }
  take(v.on(topics::kGlobalMap.name, OccupancyGrid{}));
  take(v.on(topics::kRobotMap.name, OccupancyGrid{}));
  take(v.on(topics::kRobotScan.name, LaserScan{}));
  take(v.on(topics::kRobotTrajectory.name, Trajectory{}));
  std::set<std::string> listed;
  for (const auto& [topic, config] : three_d.at("topics").items()) {
    listed.insert(topic);
    EXPECT_TRUE(config.at("visible").is_boolean()) << topic;
  }
  EXPECT_EQ(listed, made);
  // The raw panels name sensornet topics.
  for (const char* panel : {"RawMessages!status", "RawMessages!poses"}) {
    const std::string topic = layout.at("configById").at(panel).at("topicPath");
    EXPECT_TRUE(std::regex_match(topic, std::regex("sensornet/[a-z_/]+"))) << topic;
  }
}

}  // namespace
}  // namespace sensornet::viz

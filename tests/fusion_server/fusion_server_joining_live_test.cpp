// fusion_server live over DDS with map joining on (fusion.joining), on mixed vendors: the
// test plays robot_node's part on the other vendor, publishing a robot map, the back end's
// pose graph and its finished submaps (all latched, written before fusion_server starts: it
// joins late), and a sensor's local map. fusion_server locks the sensor, solves it into the
// graph, and publishes it at its joint pose, which puts back what the robot's chain drifted.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>

#include "drifted_pair.hpp"
#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "vendor_param.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
using namespace fusion::testing_support;
using Clock = std::chrono::steady_clock;

class FusionServerJoiningLive : public ::testing::TestWithParam<dds::Vendor> {};

TEST_P(FusionServerJoiningLive, ALateServerGetsEverySubmapAndPublishesTheJointPose) {
  testing::DomainLease domain;
  const dds::Vendor fusion_vendor = GetParam();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sensornet-joining-live-" + std::to_string(domain.id()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "fusion.yaml") << "log_level: info\nserver: {robot_id: robot}\n"
                                     << "fusion: {joining: {enabled: true, min_period: 0}}\n"
                                     << "dds: {vendor: " << dds::to_string(fusion_vendor)
                                     << ", domain: " << domain.id() << ", loopback: true}\n";

  DriftedPair p;
  dds::Participant robot(testing::loopback_options(dds::other(fusion_vendor), domain.id()));
  auto map_writer = robot.create_writer(topics::kRobotMap);
  auto graph_writer = robot.create_writer(topics::kRobotGraph);
  auto submap_writer = robot.create_writer(topics::kRobotSubmap);
  auto local_writer = robot.create_writer(topics::kSensorMap);
  auto estimates = robot.create_reader(topics::kSensorPose);
  auto status = robot.create_reader(topics::kStatus);

  std::vector<uint32_t> nodes;
  for (const auto& s : p.submaps) {
    submap_writer.write(submap_message(s));
    nodes.push_back(s.node);
  }
  graph_writer.write(message_of(p.graph, 1, nodes));
  OccupancyGrid local = p.sensor_map;
  local.map_id = "s";
  local_writer.write(local);
  OccupancyGrid world = fusion::testing::intel();
  world.map_id = "robot";
  world.header.frame_id = "map";
  map_writer.write(world);

  testing::ChildProcess fusion(
      {SENSORNET_FUSION_SERVER, "--config", (dir / "fusion.yaml").string()});
  // Successive robot maps (a lock needs two registrations that agree): another one each
  // time an estimate comes, until one carries the joint pose. Samples, not time: the
  // deadline only bounds a failure.
  std::optional<SensorPoseEstimate> joint;
  const auto deadline = Clock::now() + 120s;
  while (!joint && Clock::now() < deadline) {
    if (!estimates.wait(500ms)) continue;
    for (auto& e : estimates.take()) {
      std::printf("estimate %s: %s (%.3f, %.3f) %s\n", e.data.sensor_id.c_str(),
                  std::string(to_string(e.data.state)).c_str(), e.data.pose.pose.x,
                  e.data.pose.pose.y, e.data.reason.c_str());
      if (e.data.sensor_id == "s" && e.data.reason.find("joint pose") != std::string::npos)
        joint = e.data;
    }
    if (!joint) map_writer.write(world);
  }
  ASSERT_TRUE(joint) << "no estimate at a joint pose";
  EXPECT_EQ(joint->state, RegistrationState::kLocked);
  EXPECT_NE(joint->reason.find("joint pose: 2 submap matches"), std::string::npos) << joint->reason;
  EXPECT_LT(distance(joint->pose.pose, p.sensor), 0.02);
  EXPECT_LT(turn(joint->pose.pose, p.sensor), 0.5 * M_PI / 180.0);

  // Its status counts every submap the late server was sent, and the solve.
  std::map<std::string, uint64_t> c;
  const auto status_deadline = Clock::now() + 30s;
  while (Clock::now() < status_deadline && c["joint_solves"] == 0) {
    status.wait(500ms);
    for (auto& s : status.take()) {
      if (s.data.node_id != "fusion_server") continue;
      c.clear();
      for (const auto& kv : s.data.counters) c[kv.name] = kv.value;
    }
  }
  EXPECT_EQ(c["robot_submaps"], p.submaps.size());
  EXPECT_EQ(c["robot_graphs"], 1U);
  EXPECT_GE(c["joint_solves"], 1U);
  EXPECT_EQ(c["joint_submaps_missing"], 0U);
  EXPECT_EQ(c["rejected_inputs"], 0U);
  fusion.terminate();
  EXPECT_EQ(fusion.wait(), 0);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Vendors, FusionServerJoiningLive, testing::all_vendors(),
                         testing::vendor_name);

}  // namespace
}  // namespace sensornet

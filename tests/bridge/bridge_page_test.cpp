// The bridge's browser page (tools/bridge/web), served by sensornet-bridge itself and loaded in
// headless Chromium (Debian's, driven by playwright-core: tests/bridge/js/page_check.cjs):
// against a system that published a map of known walls, a robot with its path, two sensors and
// four nodes' health, the canvas is dark on the walls and light on the free floor, the robot is
// drawn, each sensor shows its state and the table lists every node.

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/dds/topics.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
using Json = nlohmann::json;

// 8 m x 6 m at 5 cm, origin (-4, -3): free inside, a wall 3 cells thick all round, a pillar of
// 1 m at the centre, the right quarter unknown.
OccupancyGrid building() {
  OccupancyGrid m;
  m.header = {Time::from_seconds(100.0), "map"};
  m.map_id = "fusion";
  m.resolution = 0.05;
  m.width = 160;
  m.height = 120;
  m.origin = {-4.0, -3.0, 0.0};
  m.data.assign(m.width * m.height, 0);
  for (uint32_t y = 0; y < m.height; ++y) {
    for (uint32_t x = 0; x < m.width; ++x) {
      int8_t& c = m.data[y * m.width + x];
      const bool wall = x < 3 || y < 3 || x >= m.width - 3 || y >= m.height - 3;
      const bool pillar = x >= 70 && x < 90 && y >= 50 && y < 70;
      if (x >= 120 && !wall) c = -1;
      if (wall || pillar) c = 100;
    }
  }
  return m;
}

SensorPoseEstimate estimate(const char* id, RegistrationState state, Pose2D at) {
  SensorPoseEstimate e;
  e.header = {Time::from_seconds(100.0), "map"};
  e.sensor_id = id;
  e.state = state;
  e.pose.pose = at;
  e.pose.covariance = {0.01, 0, 0, 0, 0.0025, 0, 0, 0, 0.001};  // 2 sigma: 0.2 m x 0.1 m
  e.fit_score = 0.9;
  e.reason = "test";
  return e;
}

NodeStatus status(const char* id, const char* role, const char* vendor) {
  NodeStatus s;
  s.header = {Time::now(), ""};
  s.node_id = id;
  s.role = role;
  s.version = "0.1.0";
  s.vendor = vendor;
  s.uptime_s = 12.5;
  s.counters = {{"scans", 42}, {"maps_published", 3}};
  return s;
}

TEST(BridgePage, ChromiumDrawsTheMapTheRobotTheSensorsAndListsEveryNode) {
  const testing::DomainLease domain;
  testing::ChildProcess bridge({SENSORNET_BRIDGE, "--dds", "fastdds", "--domain",
                                std::to_string(domain.id()), "--loopback", "--port", "0", "--stats",
                                "0", "--log-level", "warn"});
  ASSERT_EQ(bridge.read_line().rfind("bridge: ws://127.0.0.1:", 0), 0U);
  const std::string page = bridge.read_line();
  ASSERT_EQ(page.rfind("bridge: http://127.0.0.1:", 0), 0U) << page;
  const std::string url = page.substr(8);

  dds::Participant system(testing::loopback_options(dds::Vendor::kCycloneDds, domain.id()));
  auto maps = system.create_writer(topics::kGlobalMap);
  auto poses = system.create_writer(topics::kSensorPose);
  auto statuses = system.create_writer(topics::kStatus);
  auto robot = system.create_writer(topics::kRobotPose);
  auto path = system.create_writer(topics::kRobotTrajectory);
  ASSERT_TRUE(maps.wait_for_matched(1, 30s));
  ASSERT_TRUE(poses.wait_for_matched(1, 30s));
  ASSERT_TRUE(statuses.wait_for_matched(1, 30s));
  maps.write(building());
  poses.write(estimate("s1", RegistrationState::kLocked, {-2.5, 1.5, 0.5}));
  poses.write(estimate("s2", RegistrationState::kSearching, {2.0, -1.5, -1.0}));
  for (const auto& [id, role, vendor] : {std::tuple{"fusion_server", "fusion", "fastdds"},
                                         {"robot_node/robot", "robot", "cyclonedds"},
                                         {"s1", "sensor", "fastdds"},
                                         {"s2", "sensor", "cyclonedds"}})
    statuses.write(status(id, role, vendor));
  Trajectory t;
  t.header = {Time::from_seconds(100.0), "map"};
  t.robot_id = "robot";
  for (int i = 0; i <= 20; ++i)
    t.poses.push_back({Time::from_seconds(80.0 + i), {-3.0 + 0.1 * i, -2.0, 0.0}});
  path.write(t);
  RobotPose p;
  p.header = {Time::from_seconds(100.0), "map"};
  p.robot_id = "robot";
  p.pose.pose = {-1.0, -2.0, 0.0};
  ASSERT_TRUE(maps.wait_for_acks(30s));
  ASSERT_TRUE(poses.wait_for_acks(30s));
  ASSERT_TRUE(statuses.wait_for_acks(30s));

  const std::filesystem::path dir(SENSORNET_TEST_OUT);
  const Json expect = {
      {"nodes", {"fusion_server", "robot_node/robot", "s1", "s2"}},
      {"sensors", {{"s1", "locked"}, {"s2", "searching"}}},
      // Wall centres (1.5 cells in) on each side, the pillar's centre; free floor around.
      {"occupied", {{-3.925, 0.0}, {3.925, 0.0}, {0.0, -2.925}, {-2.0, 2.925}, {0.5, 0.5}}},
      {"free", {{-3.0, 0.0}, {-1.5, 2.0}, {1.5, -2.5}, {-0.5, -1.0}}},
      {"robot", true}};
  std::ofstream(dir / "page_expect.json") << expect.dump();
  // The robot pose is best effort and volatile: sent while the page loads, so that it is seen
  // whenever the page subscribes (the checker waits for the robot, up to its give-up bound).
  std::atomic<bool> done = false;
  std::thread pose_loop([&] {
    while (!done) {
      robot.write(p);
      std::this_thread::sleep_for(100ms);  // the robot's rate, not a synchronisation
    }
  });
  testing::ChildProcess check(
      {"/usr/bin/env", "NODE_PATH=" SENSORNET_NPM_DIR "/node_modules", "node",
       SENSORNET_PAGE_CHECK_JS, "--url", url, "--expect", (dir / "page_expect.json").string(),
       "--screenshot", (dir / "page.png").string(), "--timeout-s", "90"},
      {.stderr_to_stdout = true});
  const std::string output = check.read_all();
  const int rc = check.wait();
  done = true;
  pose_loop.join();
  if (rc == 77 || rc == 127)
    GTEST_SKIP() << "node, playwright-core or chromium missing:\n" << output;
  EXPECT_EQ(rc, 0) << output;
}

}  // namespace
}  // namespace sensornet

// robot_node live, fed over DDS by the simulated robot driving the Intel lab: its
// pose, path and map arrive, on mixed vendors, and the final pose is where the robot
// really ended: within 0.5 m after ~20 m (measured 0.03-0.2 m; scans are best effort,
// so what the filter sees depends on timing and load).

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sensornet/dds/participant.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "vendor_param.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
const std::string kIntel = SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz";

class RobotNodeLive : public ::testing::TestWithParam<dds::Vendor> {};

TEST_P(RobotNodeLive, MapsTheRunOfTheSimulatedRobotOverDds) {
  testing::DomainLease domain;
  const std::string robot_vendor(dds::to_string(GetParam()));
  const std::string sim_vendor(dds::to_string(dds::other(GetParam())));
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sensornet-robot-live-" + std::to_string(domain.id()));
  std::filesystem::create_directories(dir);

  auto path = robot_sim::load_carmen_trajectory(kIntel);
  path.resize(40);
  std::ofstream(dir / "sim.yaml") << "robot_id: robot\nlog_level: warn\nworld: {carmen: " << kIntel
                                  << "}\n"
                                  << "path:\n  waypoints: [" <<
      [&] {
        std::string s;
        for (const auto& p : path) {
          s += (s.empty() ? "[" : ", [") + std::to_string(p.pose.x) + ", " +
               std::to_string(p.pose.y) + "]";
        }
        return s;
      }() << "]\n  speed: 0.5\nlidar: {scan_every: 4}\nrealtime: true\nrealtime_factor: 4.0\n"
                                  << "wait_for_reader: 30\nprogress_interval: 0\n"
                                  << "dds: {vendor: " << sim_vendor << ", domain: " << domain.id()
                                  << ", loopback: true}\n";
  std::ofstream(dir / "robot.yaml")
      << "log_level: warn\nslam: {particles: 10}\n"
      << "dds: {vendor: " << robot_vendor << ", domain: " << domain.id() << ", loopback: true}\n";

  dds::ParticipantOptions po = testing::loopback_options(GetParam(), domain.id());
  dds::Participant participant(po);
  auto poses = participant.create_reader(topics::kRobotPose);
  auto trajectories = participant.create_reader(topics::kRobotTrajectory);
  auto maps = participant.create_reader(topics::kRobotMap);

  testing::ChildProcess robot({SENSORNET_ROBOT_NODE, "--config", (dir / "robot.yaml").string()});
  testing::ChildProcess sim({SENSORNET_SIM_ROBOT, "--config", (dir / "sim.yaml").string()});
  EXPECT_EQ(sim.wait(), 0);
  // The simulator has driven the whole path: a last look at the node's output.
  std::optional<Trajectory> last_path;
  std::optional<OccupancyGrid> last_map;
  std::size_t pose_count = 0;
  auto drain = [&] {
    pose_count += poses.take().size();
    for (auto& t : trajectories.take()) last_path = std::move(t.data);
    for (auto& m : maps.take()) last_map = std::move(m.data);
  };
  robot.terminate();  // robot_node publishes its final path and map when stopping
  EXPECT_EQ(robot.wait(), 0);
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < deadline && (!last_path || !last_map)) {
    participant.spin_once(100ms);
    drain();
    maps.wait(100ms);
  }
  drain();
  EXPECT_GT(pose_count, 5U);
  ASSERT_TRUE(last_path.has_value());
  ASSERT_TRUE(last_map.has_value());
  EXPECT_GT(last_path->poses.size(), 50U);
  EXPECT_GT(last_map->width * last_map->height, 10000U);
  // The robot starts at the first waypoint (the world frame = SLAM frame: odometry
  // starts at the true pose) and ends at the last.
  const Pose2D end = last_path->poses.back().pose;
  std::printf("final pose (%.3f, %.3f), true end (%.3f, %.3f), %zu path poses\n", end.x, end.y,
              path.back().pose.x, path.back().pose.y, last_path->poses.size());
  EXPECT_NEAR(end.x, path.back().pose.x, 0.5);
  EXPECT_NEAR(end.y, path.back().pose.y, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Vendors, RobotNodeLive, testing::all_vendors(), testing::vendor_name);

}  // namespace
}  // namespace sensornet

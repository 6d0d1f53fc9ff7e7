// robot_node live, fed over DDS by the simulated robot driving the Intel lab: its
// pose, path and map arrive, on mixed vendors, and the final pose is where the robot
// really ended: within 0.5 m after ~20 m (measured 0.03-0.2 m; scans are best effort,
// so what the filter sees depends on timing and load). With the back end on (the
// default), its pose graph and its finished submaps arrive too: the last graph lists
// exactly the submaps sent on robot/submap, each in its node's frame.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>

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
  auto graphs = participant.create_reader(topics::kRobotGraph);
  auto submaps = participant.create_reader(topics::kRobotSubmap, {.queue_capacity = 1000});

  testing::ChildProcess robot({SENSORNET_ROBOT_NODE, "--config", (dir / "robot.yaml").string()});
  testing::ChildProcess sim({SENSORNET_SIM_ROBOT, "--config", (dir / "sim.yaml").string()});
  EXPECT_EQ(sim.wait(), 0);
  // The simulator has driven the whole path: a last look at the node's output.
  std::optional<Trajectory> last_path;
  std::optional<OccupancyGrid> last_map;
  std::size_t pose_count = 0;
  std::optional<RobotGraph> last_graph;
  std::map<std::string, OccupancyGrid> submap_by_id;
  std::size_t submap_samples = 0;
  auto drain = [&] {
    pose_count += poses.take().size();
    for (auto& t : trajectories.take()) last_path = std::move(t.data);
    for (auto& m : maps.take()) last_map = std::move(m.data);
    for (auto& g : graphs.take()) last_graph = std::move(g.data);
    for (auto& m : submaps.take()) {
      ++submap_samples;
      submap_by_id[m.data.map_id] = std::move(m.data);
    }
  };
  // The last graph's submaps, as the map_ids robot/submap keys them by.
  auto listed = [&] {
    std::set<std::string> ids;
    if (last_graph)
      for (uint32_t n : last_graph->submap_nodes) ids.insert("robot/submap/" + std::to_string(n));
    return ids;
  };
  auto received = [&] {
    std::set<std::string> ids;
    for (const auto& [id, m] : submap_by_id) ids.insert(id);
    return ids;
  };
  robot.terminate();  // robot_node publishes its final path and map when stopping
  EXPECT_EQ(robot.wait(), 0);
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  // The final graph (finish() lists every submap) and the submaps it lists: the two topics
  // have no order between them, so wait for both to agree.
  while (std::chrono::steady_clock::now() < deadline &&
         (!last_path || !last_map || !last_graph || last_graph->revision == 0 ||
          listed() != received() || listed().empty())) {
    participant.spin_once(100ms);
    drain();
    maps.wait(100ms);
  }
  drain();
  EXPECT_GT(pose_count, 5U);
  ASSERT_TRUE(last_graph.has_value());
  EXPECT_EQ(last_graph->robot_id, "robot");
  EXPECT_GT(last_graph->revision, 0U) << "the final optimisation's graph never arrived";
  EXPECT_FALSE(last_graph->submap_nodes.empty());
  EXPECT_EQ(listed(), received());
  EXPECT_EQ(submap_samples, submap_by_id.size()) << "a submap was sent more than once";
  for (const uint32_t n : last_graph->submap_nodes) {
    ASSERT_LT(n, last_graph->nodes.size());
    EXPECT_EQ(last_graph->nodes[n].kind, 2U);  // SubmapBackend::kSubmapNode
    const auto it = submap_by_id.find("robot/submap/" + std::to_string(n));
    if (it == submap_by_id.end()) continue;
    EXPECT_EQ(it->second.header.frame_id, it->first);
    EXPECT_EQ(it->second.data.size(), std::size_t{it->second.width} * it->second.height);
  }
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

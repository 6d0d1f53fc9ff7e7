// FusionDriver with map joining on (fusion.joining): robot_node's graph and submaps arrive as
// messages, a locked sensor is solved into the graph, and what goes out shows it: the
// sensor's estimate at its joint pose with the reason, the global map made of the submaps at
// the solved poses, the status counting graphs, submaps and solves. Off, nothing of it.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "drifted_pair.hpp"
#include "driver_test_support.hpp"
#include "sensornet/fusion_server/fusion_driver.hpp"

namespace sensornet::fusion_server {
namespace {

using testing_support::counter;
using testing_support::setup;

using namespace fusion::testing_support;

// Drives the driver until sensor "s" is locked on the true world (its registration against
// successive robot maps agreeing); returns the time reached.
double lock_the_sensor(FusionDriver& d, const DriftedPair& p) {
  OccupancyGrid robot = fusion::testing::intel();
  robot.map_id = "robot";
  OccupancyGrid local = p.sensor_map;
  local.map_id = "s";
  d.on_local_map(local, 0.0);
  double t = 0.0;
  for (int k = 0; k < 6; ++k) {
    t += 1.0;
    d.on_robot_map(robot, t);  // a new version each time: successive robot maps
    d.tick(t, Time::from_seconds(t));
    const auto& r = d.core().sensors().at("s");
    if (r.state == RegistrationState::kLocked) return t;
  }
  ADD_FAILURE() << "s never locked: " << d.core().sensors().at("s").reason;
  return t;
}

TEST(FusionDriverJoining, ALockedSensorIsSolvedIntoTheRobotsGraphAndTheGlobalMapIsMadeOfSubmaps) {
  DriftedPair p;
  FusionServerOptions o;
  o.joining.enabled = true;
  o.joining.min_period = 0.0;
  FusionDriver d(o, setup(), 0.0);
  double t = lock_the_sensor(d, p);
  const Pose2D registered = d.core().sensors().at("s").estimate.pose;

  std::vector<uint32_t> nodes;
  for (const auto& s : p.submaps) nodes.push_back(s.node);
  RobotGraph other = message_of(p.graph, 1, nodes);
  other.robot_id = "another robot";
  d.on_robot_graph(other, t);  // not ours: ignored
  d.on_robot_graph(message_of(p.graph, 1, nodes), t);
  for (const auto& s : p.submaps) d.on_robot_submap(submap_message(s), t);
  d.on_robot_submap(submap_message(p.submaps[0], "another robot"), t);  // ignored

  t += 1.0;
  const FusionOutputs out = d.tick(t, Time::from_seconds(t));
  ASSERT_EQ(d.joining().solves(), 1U);
  ASSERT_EQ(d.joint_poses().count("s"), 1U);
  const SensorPoseEstimate* e = nullptr;
  for (const auto& x : out.estimates)
    if (x.sensor_id == "s") e = &x;
  ASSERT_NE(e, nullptr) << "no estimate of s after the solve";
  EXPECT_EQ(e->state, RegistrationState::kLocked);
  EXPECT_NE(e->reason.find("joint pose: 2 submap matches"), std::string::npos) << e->reason;
  EXPECT_LT(distance(e->pose.pose, p.sensor), 0.02);
  EXPECT_LT(turn(e->pose.pose, p.sensor), 0.5 * M_PI / 180.0);
  EXPECT_EQ(e->pose.pose, d.joint_poses().at("s"));
  EXPECT_NE(e->pose.pose, registered);

  // The global map is made of the submaps, not of the robot map: it reaches the submap 60 m
  // out, beyond the Intel lab the robot map shows.
  ASSERT_TRUE(out.global_map);
  const OccupancyGrid& w = fusion::testing::intel();
  const Pose2D far = p.graph.pose(p.submaps[1].node);
  const OccupancyGrid& g = *out.global_map;
  auto inside = [&](const OccupancyGrid& m) {
    return far.x >= m.origin.x && far.x < m.origin.x + m.width * m.resolution &&
           far.y >= m.origin.y && far.y < m.origin.y + m.height * m.resolution;
  };
  EXPECT_TRUE(inside(g));
  EXPECT_FALSE(inside(w));
  EXPECT_EQ(out.global_map->header.frame_id, "map");
  ASSERT_TRUE(out.status);
  EXPECT_EQ(counter(*out.status, "robot_graphs"), 1U);
  EXPECT_EQ(counter(*out.status, "robot_submaps"), 3U);
  EXPECT_EQ(counter(*out.status, "joint_solves"), 1U);
  EXPECT_EQ(counter(*out.status, "joint_placed"), 1U);
  EXPECT_EQ(counter(*out.status, "joint_submaps_missing"), 0U);

  // A later registration of the locked sensor is published at the joint pose too.
  OccupancyGrid robot = w;
  robot.map_id = "robot";
  t += 1.0;
  d.on_robot_map(robot, t);
  for (const auto& x : d.tick(t, Time::from_seconds(t)).estimates) {
    if (x.sensor_id == "s" && x.state == RegistrationState::kLocked) {
      EXPECT_EQ(x.pose.pose, d.joint_poses().at("s"));
    }
  }
}

// Live, the solve runs beside the loop: the tick that starts it returns without its result,
// which comes with a later global map, the same as a solve inside the tick gives; finish()
// waits for it.
TEST(FusionDriverJoining, InTheBackgroundTheSolveLeavesTheTickAndGivesTheSamePoses) {
  DriftedPair p;
  FusionServerOptions o;
  o.joining.enabled = true;
  o.joining.min_period = 0.0;
  DriverSetup background = setup();
  background.join_in_background = true;
  FusionDriver inside(o, setup(), 0.0), beside(o, background, 0.0);
  std::vector<uint32_t> nodes;
  for (const auto& s : p.submaps) nodes.push_back(s.node);
  double t = 0.0;
  for (FusionDriver* d : {&inside, &beside}) {
    t = lock_the_sensor(*d, p);
    d->on_robot_graph(message_of(p.graph, 1, nodes), t);
    for (const auto& s : p.submaps) d->on_robot_submap(submap_message(s), t);
  }
  t += 1.0;
  inside.tick(t, Time::from_seconds(t));
  ASSERT_EQ(inside.joint_poses().count("s"), 1U);

  const FusionOutputs started = beside.tick(t, Time::from_seconds(t));
  EXPECT_TRUE(beside.joining().running());
  EXPECT_TRUE(beside.joint_poses().empty());
  for (const auto& e : started.estimates)
    EXPECT_EQ(e.reason.find("joint pose"), std::string::npos) << e.reason;
  const FusionOutputs last = beside.finish(t + 1.0, Time::from_seconds(t + 1.0));
  EXPECT_FALSE(beside.joining().running());
  ASSERT_EQ(beside.joint_poses().count("s"), 1U);
  EXPECT_LT(distance(beside.joint_poses().at("s"), inside.joint_poses().at("s")), 1e-9);
  bool published = false;
  for (const auto& e : last.estimates)
    published |= e.sensor_id == "s" && e.pose.pose == beside.joint_poses().at("s");
  EXPECT_TRUE(published) << "the joint pose was not published";
  ASSERT_TRUE(last.status);
  EXPECT_EQ(counter(*last.status, "joint_solves"), 1U);
}

// The joint pose is saved beside the state: a restarted server publishes the sensor where
// it did, not back at its registration, until the next solve; and the saved map files show
// the sensor there too.
TEST(FusionDriverJoining, ARestartedServerPublishesTheSensorAtItsJointPose) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("sensornet-joining-state-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  DriftedPair p;
  FusionServerOptions o;
  o.joining.enabled = true;
  o.joining.min_period = 0.0;
  o.server.state_dir = dir / "state";
  DriverSetup s = setup();
  s.resume = true;
  Pose2D joint;
  {
    FusionDriver d(o, s, 0.0);
    double t = lock_the_sensor(d, p);
    std::vector<uint32_t> nodes;
    for (const auto& sub : p.submaps) nodes.push_back(sub.node);
    d.on_robot_graph(message_of(p.graph, 1, nodes), t);
    for (const auto& sub : p.submaps) d.on_robot_submap(submap_message(sub), t);
    d.finish(t + 1.0, Time::from_seconds(t + 1.0));
    ASSERT_EQ(d.joint_poses().count("s"), 1U);
    joint = d.joint_poses().at("s");
    ASSERT_TRUE(d.save_error().empty()) << d.save_error();
  }
  FusionDriver again(o, s, 0.0);
  ASSERT_EQ(again.joint_poses().count("s"), 1U) << "the joint pose was not resumed";
  EXPECT_EQ(again.joint_poses().at("s"), joint);
  ASSERT_EQ(again.core().sensors().at("s").state, RegistrationState::kLocked);
  EXPECT_NE(again.core().sensors().at("s").estimate.pose, joint) << "the registration stays apart";
  bool published = false;
  for (const auto& e : again.tick(1.0, Time::from_seconds(1.0)).estimates) {
    if (e.sensor_id != "s") continue;
    published = true;
    EXPECT_EQ(e.pose.pose, joint);
    EXPECT_NE(e.reason.find("joint pose"), std::string::npos) << e.reason;
  }
  EXPECT_TRUE(published) << "the resumed sensor was not published";
  fs::remove_all(dir);
}

TEST(FusionDriverJoining, OffTheGraphIsCountedButNeverSolvedAndMissingSubmapsAreCounted) {
  DriftedPair p;
  FusionServerOptions o;  // joining off by default
  FusionDriver d(o, setup(), 0.0);
  double t = lock_the_sensor(d, p);
  std::vector<uint32_t> nodes;
  for (const auto& s : p.submaps) nodes.push_back(s.node);
  d.on_robot_graph(message_of(p.graph, 1, nodes), t);
  d.on_robot_submap(submap_message(p.submaps[0]), t);
  t += 1.0;
  const FusionOutputs out = d.tick(t, Time::from_seconds(t));
  EXPECT_EQ(d.joining().solves(), 0U);
  EXPECT_TRUE(d.joint_poses().empty());
  ASSERT_TRUE(out.status);
  EXPECT_EQ(counter(*out.status, "robot_graphs"), 1U);
  EXPECT_EQ(counter(*out.status, "joint_submaps_missing"), 2U);
}

TEST(FusionDriverJoining, ABrokenGraphIsRejectedNamedAndCounted) {
  DriftedPair p;
  FusionServerOptions o;
  o.joining.enabled = true;
  FusionDriver d(o, setup(), 0.0);
  RobotGraph bad = message_of(p.graph, 1, {p.submaps[0].node});
  bad.edges[0].to = 77;
  d.on_robot_graph(bad, 0.0);
  EXPECT_EQ(d.rejected_inputs(), 1U);
  const FusionOutputs out = d.tick(1.0, Time::from_seconds(1.0));
  ASSERT_TRUE(out.status);
  EXPECT_EQ(counter(*out.status, "robot_graphs"), 0U);
  EXPECT_FALSE(out.status->last_error.empty());
}

}  // namespace
}  // namespace sensornet::fusion_server

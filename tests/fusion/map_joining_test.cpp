// fusion::MapJoining: robot_node's graph and submaps as they arrive on the wire, the locked
// sensors solved into them, and the robot's map made again of the submaps at the optimised
// poses.
#include "sensornet/fusion/map_joining.hpp"

#include <gtest/gtest.h>

#include <optional>

#include <stdexcept>
#include <string>

#include "drifted_pair.hpp"

namespace sensornet::fusion {
namespace {

using namespace testing_support;

TEST(MapJoining, AGraphTheOptimiserRefusesIsNamedAndTheOneHeldStays) {
  DriftedPair p;
  MapJoining joining(MapJoiningOptions{}, "robot");
  joining.on_graph(message_of(p.graph, 3, {p.submaps[0].node}));
  RobotGraph bad = message_of(p.graph, 4, {p.submaps[0].node, 99});
  EXPECT_THROW(joining.on_graph(bad), std::invalid_argument);
  bad = message_of(p.graph, 4, {p.submaps[0].node});
  bad.edges[0].to = 99;
  EXPECT_THROW(joining.on_graph(bad), std::invalid_argument);
  EXPECT_EQ(joining.revision(), 3U);
  EXPECT_EQ(joining.graphs(), 1U);
  // Older: ignored; the same revision naming another finished submap: taken.
  joining.on_graph(message_of(p.graph, 2, {p.submaps[0].node, p.submaps[1].node}));
  EXPECT_EQ(joining.graphs(), 1U);
  joining.on_graph(message_of(p.graph, 3, {p.submaps[0].node, p.submaps[1].node}));
  EXPECT_EQ(joining.graphs(), 2U);
}

TEST(MapJoining, SubmapIdsNameTheRobotAndTheNode) {
  EXPECT_EQ(submap_node_of("robot/submap/12", "robot"), 12U);
  EXPECT_EQ(submap_node_of("robot/submap/0", "robot"), 0U);
  EXPECT_FALSE(submap_node_of("other/submap/12", "robot"));
  EXPECT_FALSE(submap_node_of("robot/submap/", "robot"));
  EXPECT_FALSE(submap_node_of("robot/submap/12x", "robot"));
  EXPECT_FALSE(submap_node_of("robot/submap/-1", "robot"));
  EXPECT_FALSE(submap_node_of("robot/submap/99999999999", "robot"));
  EXPECT_FALSE(submap_node_of("robot", "robot"));
}

TEST(MapJoining, ALockedSensorPullsTheDriftedSubmapBackInTheRobotsMap) {
  DriftedPair p;
  MapJoiningOptions o;
  o.enabled = true;
  MapJoining joining(o, "robot");
  const std::vector<uint32_t> nodes = {p.submaps[0].node, p.submaps[1].node, p.submaps[2].node};
  joining.on_graph(message_of(p.graph, 1, nodes));
  EXPECT_FALSE(joining.ready());  // no submap yet
  EXPECT_FALSE(joining.on_submap(submap_message(p.submaps[0], "other")));
  for (const JointSubmap& s : p.submaps) {
    EXPECT_FALSE(joining.ready());
    EXPECT_TRUE(joining.on_submap(submap_message(s)));
  }
  ASSERT_TRUE(joining.ready());
  ASSERT_TRUE(joining.due(0.0, {"s"}));

  const Pose2D estimate = geometry::compose(p.sensor, Pose2D{0.04, -0.03, 0.01});
  const JoinedMaps j = joining.solve(0.0, {{"s", estimate, &p.sensor_map}});
  EXPECT_EQ(j.revision, 1U);
  EXPECT_EQ(j.submaps, 3U);
  ASSERT_EQ(j.sensor_edges, 2U);
  const Pose2D s = j.sensors.at("s").pose;
  EXPECT_LT(distance(s, p.sensor), 0.02);
  EXPECT_LT(turn(s, p.sensor), 0.5 * M_PI / 180.0);

  // The robot's map of the joined submaps: where the drifted submap was put back, its walls
  // lie on the world's. Every occupied cell of the joined map near B is on a world wall
  // (within a cell of one).
  const OccupancyGrid& m = j.robot_map;
  EXPECT_EQ(m.map_id, "robot");
  const OccupancyGrid& w = sensornet::fusion::testing::intel();
  ASSERT_EQ(m.resolution, w.resolution);
  std::size_t walls = 0, on_world_walls = 0;
  for (uint32_t y = 0; y < m.height; ++y) {
    for (uint32_t x = 0; x < m.width; ++x) {
      if (m.data[std::size_t{y} * m.width + x] < 65) continue;
      const double cx = m.origin.x + (x + 0.5) * m.resolution;
      const double cy = m.origin.y + (y + 0.5) * m.resolution;
      if (std::hypot(cx - p.b.x, cy - p.b.y) > 3.0) continue;
      ++walls;
      bool near = false;
      const long wx = static_cast<long>(std::floor((cx - w.origin.x) / w.resolution));
      const long wy = static_cast<long>(std::floor((cy - w.origin.y) / w.resolution));
      for (long dy = -1; dy <= 1 && !near; ++dy)
        for (long dx = -1; dx <= 1 && !near; ++dx) {
          const long ix = wx + dx, iy = wy + dy;
          if (ix < 0 || iy < 0 || ix >= static_cast<long>(w.width) ||
              iy >= static_cast<long>(w.height))
            continue;
          near =
              w.data[static_cast<std::size_t>(iy) * w.width + static_cast<std::size_t>(ix)] >= 65;
        }
      on_world_walls += near;
    }
  }
  ASSERT_GT(walls, 100U);
  EXPECT_GT(static_cast<double>(on_world_walls) / static_cast<double>(walls), 0.95)
      << on_world_walls << " of " << walls;

  // Not again before min_period, nor after it with nothing new; a newer graph or another
  // set of locked sensors is.
  EXPECT_FALSE(joining.due(1.0, {"s"}));
  EXPECT_FALSE(joining.due(o.min_period + 1.0, {"s"}));
  EXPECT_TRUE(joining.due(o.min_period + 1.0, {"s", "t"}));
  joining.on_graph(message_of(p.graph, 1, nodes));  // the same revision: ignored
  EXPECT_FALSE(joining.due(o.min_period + 1.0, {"s"}));
  joining.on_graph(message_of(p.graph, 2, nodes));
  EXPECT_TRUE(joining.due(o.min_period + 1.0, {"s"}));
  EXPECT_EQ(joining.revision(), 2U);
}

TEST(MapJoining, ASolveThatThrowsIsNotTriedAgainUntilSomethingChanges) {
  DriftedPair p;
  MapJoiningOptions o;
  o.enabled = true;
  o.min_period = 0.0;
  MapJoining joining(o, "robot");
  joining.on_graph(message_of(p.graph, 1, {p.submaps[0].node}));
  OccupancyGrid broken = submap_message(p.submaps[0]);
  broken.data.pop_back();  // cells that do not match its size
  joining.on_submap(broken);
  ASSERT_TRUE(joining.due(0.0, {"s"}));
  EXPECT_THROW(joining.solve(0.0, {{"s", p.sensor, &p.sensor_map}}), std::invalid_argument);
  EXPECT_EQ(joining.solves(), 0U);
  EXPECT_FALSE(joining.due(1.0, {"s"}));
  joining.on_submap(submap_message(p.submaps[0]));
  joining.on_graph(message_of(p.graph, 2, {p.submaps[0].node}));
  ASSERT_TRUE(joining.due(1.0, {"s"}));
  joining.solve(1.0, {{"s", p.sensor, &p.sensor_map}});
  EXPECT_EQ(joining.solves(), 1U);
}

TEST(MapJoining, StartedOnItsOwnThreadTheSolveGivesWhatSolveGivesOnCopiesOfItsInputs) {
  DriftedPair p;
  MapJoiningOptions o;
  o.enabled = true;
  o.min_period = 0.0;
  const std::vector<uint32_t> nodes = {p.submaps[0].node, p.submaps[1].node, p.submaps[2].node};
  auto fed = [&](MapJoining& j) {
    j.on_graph(message_of(p.graph, 1, nodes));
    for (const JointSubmap& s : p.submaps) j.on_submap(submap_message(s));
  };
  const Pose2D estimate = geometry::compose(p.sensor, Pose2D{0.04, -0.03, 0.01});
  MapJoining now(o, "robot"), later(o, "robot");
  fed(now);
  fed(later);
  const JoinedMaps a = now.solve(0.0, {{"s", estimate, &p.sensor_map}});

  EXPECT_FALSE(later.poll());  // nothing started
  {
    // The caller's map goes away at once: the solve works on its own copy.
    OccupancyGrid caller_map = p.sensor_map;
    ASSERT_TRUE(later.start(0.0, {{"s", estimate, &caller_map}}));
    caller_map = OccupancyGrid{};
  }
  EXPECT_TRUE(later.running());
  EXPECT_FALSE(later.start(0.0, {{"s", estimate, &p.sensor_map}})) << "one at a time";
  EXPECT_THROW(later.solve(0.0, {{"s", estimate, &p.sensor_map}}), std::logic_error);
  // Arrivals while it runs do not touch it; they are the next solve's.
  later.on_graph(message_of(p.graph, 2, nodes));
  const std::optional<JoinedMaps> b = later.poll(/*wait=*/true);
  ASSERT_TRUE(b);
  EXPECT_FALSE(later.running());
  EXPECT_EQ(later.solves(), 1U);
  EXPECT_EQ(b->revision, 1U);
  EXPECT_EQ(b->sensor_edges, a.sensor_edges);
  EXPECT_LT(distance(b->sensors.at("s").pose, a.sensors.at("s").pose), 1e-9);
  EXPECT_EQ(b->robot_map.data, a.robot_map.data);
  EXPECT_TRUE(later.due(1.0, {"s"})) << "revision 2 came during the solve";
}

TEST(MapJoining, AStartedSolveThatThrowsRethrowsAtPoll) {
  DriftedPair p;
  MapJoiningOptions o;
  o.enabled = true;
  MapJoining joining(o, "robot");
  EXPECT_FALSE(joining.start(0.0, {{"s", p.sensor, &p.sensor_map}})) << "not ready";
  joining.on_graph(message_of(p.graph, 1, {p.submaps[0].node}));
  OccupancyGrid broken = submap_message(p.submaps[0]);
  broken.data.pop_back();
  joining.on_submap(broken);
  ASSERT_TRUE(joining.start(0.0, {{"s", p.sensor, &p.sensor_map}}));
  EXPECT_THROW(joining.poll(/*wait=*/true), std::invalid_argument);
  EXPECT_FALSE(joining.running());
  EXPECT_EQ(joining.solves(), 0U);
}

TEST(MapJoining, OffItIsNeverDueAndBadOptionsAreNamed) {
  DriftedPair p;
  MapJoining joining(MapJoiningOptions{}, "robot");
  joining.on_graph(message_of(p.graph, 1, {p.submaps[0].node}));
  joining.on_submap(submap_message(p.submaps[0]));
  EXPECT_TRUE(joining.ready());
  EXPECT_FALSE(joining.due(0.0, {"s"}));
  MapJoiningOptions o;
  o.submap_weight = 0.0;
  try {
    MapJoining bad(o, "robot");
    FAIL() << "accepted submap_weight 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("submap_weight"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sensornet::fusion

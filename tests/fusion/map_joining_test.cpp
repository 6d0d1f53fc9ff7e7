// fusion::MapJoining: robot_node's graph and submaps as they arrive on the wire, the locked
// sensors solved into them, and the robot's map made again of the submaps at the optimised
// poses.
#include "sensornet/fusion/map_joining.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "drifted_pair.hpp"

namespace sensornet::fusion {
namespace {

using namespace testing_support;

// The graph as robot_node would send it (its own conversion is robot_node's; this one is
// the test's, field by field).
RobotGraph message_of(const pose_graph::PoseGraph& g, uint64_t revision,
                      const std::vector<uint32_t>& submaps) {
  RobotGraph m;
  m.robot_id = "robot";
  m.header.frame_id = "map";
  m.revision = revision;
  for (const auto& n : g.node_list()) m.nodes.push_back({n.pose, n.kind, n.fixed});
  for (const auto& e : g.edge_list()) {
    GraphEdge o;
    o.from = e.from;
    o.to = e.to;
    o.measured = e.measured;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        o.information[static_cast<std::size_t>(3 * r + c)] = e.information(r, c);
    o.loss = static_cast<uint8_t>(e.loss.kind);
    o.loss_scale = e.loss.scale;
    o.active = e.active;
    m.edges.push_back(o);
  }
  m.submap_nodes = submaps;
  return m;
}

OccupancyGrid submap_message(const JointSubmap& s, const std::string& robot = "robot") {
  OccupancyGrid g = *s.grid;
  g.map_id = robot + "/submap/" + std::to_string(s.node);
  g.header.frame_id = g.map_id;
  return g;
}

TEST(MapJoining, TheGraphOnTheWireIsTheOptimisersGraphFieldByField) {
  pose_graph::PoseGraph g;
  g.add_node({1.0, 2.0, 0.3}, 2, true);
  g.add_node({1.5, 2.5, -3.1}, 1);
  g.add_node({4.0, -2.0, 1.0}, 2);
  Eigen::Matrix3d info;
  info << 100, 1, 2, 1, 200, 3, 2, 3, 900;
  g.add_edge(0, 1, {0.5, 0.4, 2.9}, info);
  g.add_edge(1, 2, {2.0, -1.0, 0.1}, info, pose_graph::Loss::huber(2.0));
  const auto closure = g.add_edge(0, 2, {3.0, -4.0, 0.7}, info, pose_graph::Loss::cauchy(5.0));
  g.set_edge_active(closure, false);

  const pose_graph::PoseGraph back = graph_from_message(message_of(g, 7, {0, 2}));
  ASSERT_EQ(back.nodes(), 3U);
  ASSERT_EQ(back.edges(), 3U);
  for (pose_graph::NodeId n = 0; n < 3; ++n) {
    EXPECT_EQ(back.node(n).pose, g.node(n).pose);
    EXPECT_EQ(back.node(n).kind, g.node(n).kind);
    EXPECT_EQ(back.node(n).fixed, g.node(n).fixed);
  }
  for (pose_graph::EdgeId e = 0; e < 3; ++e) {
    EXPECT_EQ(back.edge(e).from, g.edge(e).from);
    EXPECT_EQ(back.edge(e).to, g.edge(e).to);
    EXPECT_EQ(back.edge(e).measured, g.edge(e).measured);
    EXPECT_EQ(back.edge(e).information, g.edge(e).information);
    EXPECT_EQ(back.edge(e).sqrt_information, g.edge(e).sqrt_information);
    EXPECT_EQ(back.edge(e).loss.kind, g.edge(e).loss.kind);
    EXPECT_EQ(back.edge(e).loss.scale, g.edge(e).loss.scale);
    EXPECT_EQ(back.edge(e).active, g.edge(e).active);
  }

  RobotGraph bad = message_of(g, 7, {0, 2});
  bad.edges[1].to = 3;
  EXPECT_THROW(graph_from_message(bad), std::invalid_argument);
  bad = message_of(g, 7, {0, 5});
  EXPECT_THROW(graph_from_message(bad), std::invalid_argument);
  bad = message_of(g, 7, {0, 2});
  bad.edges[0].loss = 3;
  EXPECT_THROW(graph_from_message(bad), std::invalid_argument);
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

// PoseGraph <-> RobotGraph (sensornet/pose_graph/graph_message.hpp): every field both ways,
// bit for bit, and what from_message refuses.

#include "sensornet/pose_graph/graph_message.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "sensornet/messages/cdr.hpp"

namespace sensornet::pose_graph {
namespace {

PoseGraph a_graph() {
  PoseGraph g;
  g.add_node({0.0, 0.0, 0.0}, 1, true);
  g.add_node({1.5, -0.25, 0.75}, 2);
  g.add_node({2.0, 0.5, -3.0}, 1);
  g.add_node({-4.0, 9.0, 3.1}, 7);
  Eigen::Matrix3d info;
  info << 400.0, 12.5, -3.0, 12.5, 250.0, 1.25, -3.0, 1.25, 900.0;
  g.add_edge(0, 1, {1.5, -0.25, 0.75}, info);
  g.add_edge(1, 2, {0.5, 0.7, 2.5}, 2.0 * info, Loss::huber(3.0));
  g.add_edge(3, 0, {-1.0, 2.0, -0.5}, Eigen::Matrix3d::Identity() * 7.0, Loss::cauchy(5.0));
  g.add_edge(2, 3, {0.1, 0.2, 0.3}, info, Loss::cauchy(2.5));
  g.set_edge_active(3, false);
  return g;
}

TEST(GraphMessage, CarriesEveryNodeAndEdgeField) {
  const PoseGraph g = a_graph();
  const RobotGraph m = to_message(g, {1});
  ASSERT_EQ(m.nodes.size(), 4U);
  ASSERT_EQ(m.edges.size(), 4U);
  EXPECT_EQ(m.submap_nodes, (std::vector<uint32_t>{1}));
  for (std::size_t i = 0; i < 4; ++i) {
    const Node& n = g.node(static_cast<NodeId>(i));
    EXPECT_EQ(m.nodes[i].pose, n.pose);
    EXPECT_EQ(m.nodes[i].kind, n.kind);
    EXPECT_EQ(m.nodes[i].fixed, n.fixed);
    const Edge& e = g.edge(static_cast<EdgeId>(i));
    EXPECT_EQ(m.edges[i].from, e.from);
    EXPECT_EQ(m.edges[i].to, e.to);
    EXPECT_EQ(m.edges[i].measured, e.measured);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(m.edges[i].information[static_cast<std::size_t>(r * 3 + c)], e.information(r, c));
    EXPECT_EQ(m.edges[i].loss, static_cast<uint8_t>(e.loss.kind));
    EXPECT_EQ(m.edges[i].loss_scale, e.loss.scale);
    EXPECT_EQ(m.edges[i].active, e.active);
  }
  // Row-major: the (0, 1) entry is 12.5 and the (0, 2) entry -3.
  EXPECT_EQ(m.edges[0].information[1], 12.5);
  EXPECT_EQ(m.edges[0].information[2], -3.0);
  EXPECT_EQ(m.edges[1].loss, 1);
  EXPECT_EQ(m.edges[2].loss, 2);
  EXPECT_FALSE(m.edges[3].active);
}

TEST(GraphMessage, RoundTripsThroughTheWireBitForBit) {
  const PoseGraph g = a_graph();
  RobotGraph m = to_message(g, {1});
  m.robot_id = "r1";
  m.header.frame_id = "map";
  const PoseGraph back = from_message(cdr::decode<RobotGraph>(cdr::encode(m)));
  ASSERT_EQ(back.nodes(), g.nodes());
  ASSERT_EQ(back.edges(), g.edges());
  for (NodeId i = 0; i < g.nodes(); ++i) {
    EXPECT_EQ(back.node(i).pose, g.node(i).pose);
    EXPECT_EQ(back.node(i).kind, g.node(i).kind);
    EXPECT_EQ(back.node(i).fixed, g.node(i).fixed);
  }
  for (EdgeId i = 0; i < g.edges(); ++i) {
    const Edge& a = g.edge(i);
    const Edge& b = back.edge(i);
    EXPECT_EQ(b.from, a.from);
    EXPECT_EQ(b.to, a.to);
    EXPECT_EQ(b.measured, a.measured);
    EXPECT_EQ(b.information, a.information);
    EXPECT_EQ(b.sqrt_information, a.sqrt_information);
    EXPECT_EQ(b.loss.kind, a.loss.kind);
    EXPECT_EQ(b.loss.scale, a.loss.scale);
    EXPECT_EQ(b.active, a.active);
  }
  EXPECT_EQ(to_message(back, {1}).edges, m.edges);
}

TEST(GraphMessage, FromMessageRefusesWhatAPoseGraphCannotHold) {
  const RobotGraph good = to_message(a_graph());
  RobotGraph m = good;
  m.edges[1].loss = 3;
  EXPECT_THROW((void)from_message(m), std::invalid_argument);
  m = good;
  m.edges[0].to = 9;
  EXPECT_THROW((void)from_message(m), std::invalid_argument);
  m = good;
  m.edges[0].to = m.edges[0].from;
  EXPECT_THROW((void)from_message(m), std::invalid_argument);
  m = good;
  m.edges[0].information[1] = 0.0;  // no longer symmetric
  EXPECT_THROW((void)from_message(m), std::invalid_argument);
  m = good;
  m.edges[0].information = {};  // not positive definite
  EXPECT_THROW((void)from_message(m), std::invalid_argument);
  m = good;
  m.edges[2].loss_scale = 0.0;
  EXPECT_THROW((void)from_message(m), std::invalid_argument);
  m = good;
  m.nodes[2].pose.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)from_message(m), std::invalid_argument);
  EXPECT_NO_THROW((void)from_message(good));
}

}  // namespace
}  // namespace sensornet::pose_graph

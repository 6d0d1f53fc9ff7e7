// Optimising a snapshot while the live graph grows, then PoseGraph::apply (its rule is in
// pose_graph.hpp): what the front end added meanwhile moves rigidly with its anchor.

#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"
#include "square_loop.hpp"

namespace sensornet::pose_graph {
namespace {

enum Kind : NodeKind { kScan = 0, kSensor = 1 };

bool same_bits(const Pose2D& a, const Pose2D& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_near(const Pose2D& a, const Pose2D& b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(geometry::wrap_angle(a.theta - b.theta), 0.0, tolerance);
}

TEST(PoseGraphBackground, NodesAddedSinceTheSnapshotMoveWithTheirAnchor) {
  auto loop = testing::drifting_square();
  PoseGraph& live = loop.graph;
  const PoseGraph snapshot = live;  // handed to the background thread

  // Meanwhile the front end drives on from the last node (a chain of 10 scans) ...
  const Eigen::Matrix3d info = testing::odometry_information();
  std::vector<NodeId> chain;
  NodeId previous = 99;
  for (int i = 0; i < 10; ++i) {
    const Pose2D step{0.4, 0.0, 0.02};
    const NodeId n = live.add_node(geometry::compose(live.pose(previous), step), kScan);
    live.add_edge(previous, n, step, info);
    chain.push_back(n);
    previous = n;
  }
  // ... a sensor is seen from snapshot nodes 40 and 60 ...
  const NodeId sensor = live.add_node(geometry::compose(live.pose(40), Pose2D{1, 2, 0.5}), kSensor);
  live.add_edge(40, sensor, {1, 2, 0.5}, info);
  live.add_edge(60, sensor, geometry::between(live.pose(60), live.pose(sensor)), info);
  // ... one node is not connected yet, one is placed fixed (a surveyed sensor).
  const NodeId loose = live.add_node({5, 5, 0}, kSensor);
  const NodeId surveyed = live.add_node({-1, -1, 0}, kSensor, true);
  live.add_edge(chain.back(), surveyed, {0, 0, 0}, info);

  const PoseGraph before = live;
  const OptimizeResult result = optimize(snapshot, OptimizerOptions{});
  ASSERT_EQ(result.poses.size(), snapshot.nodes());
  live.apply(result);

  for (NodeId id = 0; id < snapshot.nodes(); ++id) {
    EXPECT_TRUE(same_bits(live.pose(id), result.poses[id])) << "node " << id;
  }
  // The chain's anchor is node 99 (its only snapshot neighbour), which moved metres.
  const Pose2D correction99 =
      geometry::compose(result.poses[99], geometry::inverse(before.pose(99)));
  EXPECT_GT(testing::position_gap(live.pose(99), before.pose(99)), 1.0);
  for (const NodeId n : chain) {
    expect_near(live.pose(n), geometry::compose(correction99, before.pose(n)), 1e-12);
    expect_near(geometry::between(live.pose(99), live.pose(n)),
                geometry::between(before.pose(99), before.pose(n)), 1e-12);
    EXPECT_GT(testing::position_gap(live.pose(n), before.pose(n)), 1.0);
  }
  // The sensor's anchor is the higher of its snapshot neighbours, 60.
  const Pose2D correction60 =
      geometry::compose(result.poses[60], geometry::inverse(before.pose(60)));
  expect_near(live.pose(sensor), geometry::compose(correction60, before.pose(sensor)), 1e-12);
  EXPECT_EQ(live.node(sensor).kind, kSensor);
  EXPECT_TRUE(same_bits(live.pose(loose), before.pose(loose)));
  EXPECT_TRUE(same_bits(live.pose(surveyed), before.pose(surveyed)));

  // The next optimisation sees everything: the graph converges from the re-anchored poses.
  const OptimizeResult next = live.optimize(OptimizerOptions{});
  EXPECT_TRUE(next.summary.converged()) << next.summary.message;
  EXPECT_EQ(next.poses.size(), live.nodes());
}

TEST(PoseGraphBackground, InPlaceEqualsSnapshotThenApply) {
  auto a = testing::drifting_square();
  auto b = a;
  a.graph.optimize(OptimizerOptions{});
  b.graph.apply(optimize(b.graph, OptimizerOptions{}));
  const auto pa = testing::poses_of(a.graph);
  const auto pb = testing::poses_of(b.graph);
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(same_bits(pa[i], pb[i])) << i;
}

TEST(PoseGraphBackground, AResultOfABiggerGraphIsRejected) {
  auto loop = testing::drifting_square();
  const OptimizeResult result = optimize(loop.graph, OptimizerOptions{});
  PoseGraph small;
  small.add_node({0, 0, 0});
  EXPECT_THROW(small.apply(result), std::invalid_argument);
}

}  // namespace
}  // namespace sensornet::pose_graph

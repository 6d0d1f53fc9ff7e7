// Fixed nodes, the gauge, determinism and input checks.

#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"
#include "square_loop.hpp"

namespace sensornet::pose_graph {
namespace {

using testing::poses_of;

bool same_bits(const Pose2D& a, const Pose2D& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(PoseGraphFixed, FixedNodesKeepTheirPoseBitForBit) {
  auto loop = testing::drifting_square();
  loop.graph.set_fixed(50, true);  // at its dead-reckoned pose, ~2 m off the truth
  const Pose2D n0 = loop.graph.pose(0);
  const Pose2D n50 = loop.graph.pose(50);
  const Pose2D n99 = loop.graph.pose(99);
  loop.graph.optimize(OptimizerOptions{});
  EXPECT_TRUE(same_bits(loop.graph.pose(0), n0));
  EXPECT_TRUE(same_bits(loop.graph.pose(50), n50));
  EXPECT_GT(testing::position_gap(loop.graph.pose(99), n99), 1.0);
}

TEST(PoseGraphFixed, AFixedNodeOtherThanTheFirstHoldsTheGauge) {
  auto loop = testing::drifting_square();
  loop.graph.set_fixed(0, false);
  loop.graph.set_fixed(30, true);
  const Pose2D n0 = loop.graph.pose(0);
  const Pose2D n30 = loop.graph.pose(30);
  loop.graph.optimize(OptimizerOptions{});
  EXPECT_TRUE(same_bits(loop.graph.pose(30), n30));
  EXPECT_GT(testing::position_gap(loop.graph.pose(0), n0), 0.1);
}

TEST(PoseGraphFixed, WithNoFixedNodeTheLowestIdIsHeld) {
  auto loop = testing::drifting_square();
  loop.graph.set_fixed(0, false);
  const Pose2D n0 = loop.graph.pose(0);
  const OptimizeResult result = loop.graph.optimize(OptimizerOptions{});
  EXPECT_TRUE(result.summary.converged()) << result.summary.message;
  EXPECT_TRUE(same_bits(loop.graph.pose(0), n0));
  EXPECT_FALSE(loop.graph.node(0).fixed);  // held for the solve only
}

// The hardest of the test graphs for the solver: robust closures, one of them false, from
// dead reckoning.
PoseGraph robust_graph() {
  auto loop = testing::drifting_square(Loss::huber(1.0));
  Pose2D wrong = geometry::between(loop.truth[60], loop.truth[10]);
  wrong.x += 3.0;
  loop.graph.add_edge(60, 10, wrong, testing::closure_information(), Loss::cauchy(1.0));
  return loop.graph;
}

TEST(PoseGraphDeterminism, SameGraphSameBits) {
  const PoseGraph graph = robust_graph();
  const OptimizeResult a = optimize(graph, OptimizerOptions{});
  const OptimizeResult b = optimize(graph, OptimizerOptions{});
  ASSERT_EQ(a.poses.size(), graph.nodes());
  EXPECT_EQ(a.summary.iterations, b.summary.iterations);
  EXPECT_EQ(std::memcmp(&a.summary.final_cost, &b.summary.final_cost, sizeof(double)), 0);
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    EXPECT_TRUE(same_bits(a.poses[i], b.poses[i])) << "node " << i;
  }
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    EXPECT_EQ(std::memcmp(&a.edges[i].chi2, &b.edges[i].chi2, sizeof(double)), 0) << "edge " << i;
  }
}

TEST(PoseGraphDeterminism, TwoThreadsAgreeWithOneToRounding) {
  // Not bit for bit: Ceres sums the cost in per-thread partial sums (optimize.hpp, threads).
  const PoseGraph graph = robust_graph();
  OptimizerOptions two;
  two.threads = 2;
  const OptimizeResult one_thread = optimize(graph, OptimizerOptions{});
  const OptimizeResult two_threads = optimize(graph, two);
  EXPECT_EQ(one_thread.summary.termination, two_threads.summary.termination);
  EXPECT_LT(testing::max_position_gap(one_thread.poses, two_threads.poses), 1e-8);
  EXPECT_LT(testing::max_heading_gap(one_thread.poses, two_threads.poses), 1e-9);
}

// Runs f, expecting std::invalid_argument whose message contains `what`.
template <typename F>
void expect_invalid(F f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one naming \"" << what << "\"";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(PoseGraphInput, BadNodesAndEdgesAreRejectedByName) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  PoseGraph g;
  g.add_node({0, 0, 0});
  g.add_node({1, 0, 0});
  const Eigen::Matrix3d ok = Eigen::Matrix3d::Identity();
  expect_invalid([&] { g.add_node({nan, 0, 0}); }, "initial pose is not finite");
  expect_invalid([&] { g.set_pose(1, {0, inf, 0}); }, "set_pose: pose is not finite");
  expect_invalid([&] { g.set_pose(7, {0, 0, 0}); }, "set_pose: unknown node id 7");
  expect_invalid([&] { g.add_edge(0, 2, {}, ok); }, "unknown node id 2 (the graph has 2 nodes)");
  expect_invalid([&] { g.add_edge(1, 1, {}, ok); }, "add_edge 1 -> 1: self-edge");
  expect_invalid([&] { g.add_edge(0, 1, {0, 0, nan}, ok); }, "measured pose is not finite");
  Eigen::Matrix3d bad = ok;
  bad(1, 1) = nan;
  expect_invalid([&] { g.add_edge(0, 1, {}, bad); }, "information is not finite");
  bad = ok;
  bad(0, 2) = 0.5;
  expect_invalid([&] { g.add_edge(0, 1, {}, bad); }, "information is not symmetric");
  bad = Eigen::Vector3d(1, 1, 0).asDiagonal();
  expect_invalid([&] { g.add_edge(0, 1, {}, bad); }, "information is not positive definite");
  bad = Eigen::Vector3d(1, -1, 1).asDiagonal();
  expect_invalid([&] { g.add_edge(0, 1, {}, bad); }, "information is not positive definite");
  expect_invalid([&] { g.add_edge(0, 1, {}, ok, Loss::huber(0.0)); }, "robust loss scale");
  expect_invalid([&] { g.add_edge(0, 1, {}, ok, Loss::cauchy(nan)); }, "robust loss scale");
  expect_invalid([&] { g.set_edge_active(0, false); }, "unknown edge id 0");
  EXPECT_EQ(g.edges(), 0u);  // nothing half-added
  EXPECT_EQ(g.nodes(), 2u);
  EXPECT_NO_THROW(g.add_edge(0, 1, {1, 0, 0}, ok, Loss::none()));
}

TEST(PoseGraphInput, BadOptionsAreRejectedByName) {
  PoseGraph g;
  g.add_node({0, 0, 0});
  auto with = [&](auto change) {
    OptimizerOptions o;
    change(o);
    return [&g, o] { optimize(g, o); };
  };
  expect_invalid(with([](OptimizerOptions& o) { o.threads = 0; }), "OptimizerOptions.threads");
  expect_invalid(with([](OptimizerOptions& o) { o.max_iterations = 0; }),
                 "OptimizerOptions.max_iterations");
  expect_invalid(with([](OptimizerOptions& o) { o.function_tolerance = -1.0; }),
                 "OptimizerOptions.function_tolerance");
  expect_invalid(with([](OptimizerOptions& o) {
                   o.gradient_tolerance = std::numeric_limits<double>::quiet_NaN();
                 }),
                 "OptimizerOptions.gradient_tolerance");
}

TEST(PoseGraphInput, HeadingsAreKeptInRange) {
  PoseGraph g;
  const NodeId a = g.add_node({0, 0, 3.0 * M_PI / 2.0});
  EXPECT_NEAR(g.pose(a).theta, -M_PI / 2.0, 1e-15);
  const NodeId b = g.add_node({0, 0, 0.25});
  EXPECT_EQ(g.pose(b).theta, 0.25);  // in range: untouched
}

}  // namespace
}  // namespace sensornet::pose_graph

namespace sensornet::pose_graph {
namespace {

// edge_chi2 is the whitened squared error the optimiser sees: 0 on a met edge, (d / sigma)^2
// for a position d off along x, wrapping headings.
TEST(PoseGraphEdgeChi2, WhitenedSquaredError) {
  PoseGraph g;
  const NodeId a = g.add_node({1.0, 2.0, M_PI / 2});
  const NodeId b = g.add_node({1.0, 3.0, M_PI / 2});  // 1 m ahead of a, same heading
  Eigen::Matrix3d info = Eigen::Matrix3d::Identity();
  info(0, 0) = info(1, 1) = 1.0 / (0.1 * 0.1);  // sigma 0.1 m
  info(2, 2) = 1.0 / (0.01 * 0.01);             // sigma 0.01 rad
  const EdgeId met = g.add_edge(a, b, {1.0, 0.0, 0.0}, info);
  const EdgeId off = g.add_edge(a, b, {1.2, 0.0, 0.0}, info);
  const EdgeId turned = g.add_edge(a, b, {1.0, 0.0, 2 * M_PI - 0.02}, info);
  EXPECT_NEAR(edge_chi2(g, met), 0.0, 1e-18);
  EXPECT_NEAR(edge_chi2(g, off), 4.0, 1e-9);
  EXPECT_NEAR(edge_chi2(g, turned), 4.0, 1e-6);
}

}  // namespace
}  // namespace sensornet::pose_graph

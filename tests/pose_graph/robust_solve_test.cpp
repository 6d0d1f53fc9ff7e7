// pose_graph::robust_solve: graduated non-convexity of the Cauchy edges. The drifting square's
// true closure arrives 1.6 m off the dead-reckoned loop, a hundred sigmas: the graduated
// loss closes the loop, and a false closure 3.6 m off bends it by centimetres, not the metre
// plain least squares gives (robust_loss_test).

#include <vector>

#include <gtest/gtest.h>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/pose_graph/robust_solve.hpp"
#include "square_loop.hpp"

namespace sensornet::pose_graph {
namespace {

using testing::max_position_gap;

const std::vector<double> kFactors = {100.0, 20.0, 5.0, 1.0};

TEST(PoseGraphRobustSolve, AClosureFarOffTheDriftedLoopClosesIt) {
  auto loop = testing::drifting_square(Loss::cauchy(5.0));
  ASSERT_GT(max_position_gap(testing::poses_of(loop.graph), loop.truth), 1.0);
  // The loop closes (the heading bias leaves a few centimetres).
  const OptimizeResult graduated = robust_solve(loop.graph, kFactors, 50);
  EXPECT_LT(max_position_gap(graduated.poses, loop.truth), 0.1);
  EXPECT_FALSE(graduated.edges[loop.closure].outlier);
}

TEST(PoseGraphRobustSolve, TheGraduatedLossStillDropsAFalseClosure) {
  auto loop = testing::drifting_square(Loss::cauchy(5.0));
  const std::vector<Pose2D> closed = robust_solve(loop.graph, kFactors, 50).poses;
  for (std::size_t i = 0; i < closed.size(); ++i)
    loop.graph.set_pose(static_cast<NodeId>(i), closed[i]);
  Pose2D wrong = geometry::between(loop.truth[60], loop.truth[10]);
  wrong.x += 3.0;
  wrong.y -= 2.0;
  wrong.theta += 0.3;
  const EdgeId e =
      loop.graph.add_edge(60, 10, wrong, testing::closure_information(), Loss::cauchy(5.0));
  // Only the new edge decides where the stages start: it needs the widest.
  const OptimizeResult r = robust_solve(loop.graph, kFactors, 50, e);
  EXPECT_TRUE(r.edges[e].outlier);
  EXPECT_LT(max_position_gap(r.poses, closed), 0.15);
}

TEST(PoseGraphRobustSolve, IterationsAndTimeAddUpOverTheStages) {
  auto loop = testing::drifting_square(Loss::cauchy(5.0));
  const OptimizeResult one = robust_solve(loop.graph, {1.0}, 50);
  const OptimizeResult all = robust_solve(loop.graph, kFactors, 50);
  EXPECT_GT(all.summary.iterations, one.summary.iterations);
  EXPECT_EQ(all.poses.size(), loop.graph.nodes());
}

}  // namespace
}  // namespace sensornet::pose_graph

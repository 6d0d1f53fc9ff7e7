// One false loop closure on the closed square: node 10 (first side) claimed to be, seen from
// node 60 (third side), 3.6 m and 17 degrees from where it is. As an online back end meets
// it: the loop was closed and optimised before the false closure arrives.

#include <vector>

#include <gtest/gtest.h>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"
#include "square_loop.hpp"

namespace sensornet::pose_graph {
namespace {

using testing::max_position_gap;
using testing::poses_of;

struct FalseClosure {
  std::vector<Pose2D> closed;  // the square optimised with its true closure only
  PoseGraph graph;             // that, plus the false closure
  EdgeId edge = 0;
};

FalseClosure with_false_closure(Loss loss) {
  auto loop = testing::drifting_square();
  loop.graph.optimize(OptimizerOptions{});
  FalseClosure f{poses_of(loop.graph), loop.graph, 0};
  Pose2D wrong = geometry::between(loop.truth[60], loop.truth[10]);
  wrong.x += 3.0;
  wrong.y -= 2.0;
  wrong.theta += 0.3;
  f.edge = f.graph.add_edge(60, 10, wrong, testing::closure_information(), loss);
  return f;
}

TEST(PoseGraphRobustLoss, CauchyLossRejectsAFalseClosure) {
  auto f = with_false_closure(Loss::cauchy(1.0));
  const OptimizeResult result = f.graph.optimize(OptimizerOptions{});
  EXPECT_TRUE(result.summary.converged()) << result.summary.message;
  EXPECT_LT(max_position_gap(poses_of(f.graph), f.closed), 0.01);
  const EdgeDiagnostics& d = result.edges[f.edge];
  EXPECT_TRUE(d.outlier);
  EXPECT_GT(d.chi2, 1e4);  // still hundreds of sigmas off: the graph did not bend to it
  EXPECT_LT(d.weight, 1e-4);

  // The caller drops it: the optimum is the closed square's again.
  f.graph.set_edge_active(f.edge, false);
  f.graph.optimize(OptimizerOptions{});
  EXPECT_LT(max_position_gap(poses_of(f.graph), f.closed), 1e-5);
}

TEST(PoseGraphRobustLoss, WithoutARobustLossTheFalseClosureBendsTheLoop) {
  auto f = with_false_closure(Loss::none());
  const OptimizeResult result = f.graph.optimize(OptimizerOptions{});
  EXPECT_TRUE(result.summary.converged()) << result.summary.message;
  EXPECT_GT(max_position_gap(poses_of(f.graph), f.closed), 1.0);
  EXPECT_FALSE(result.edges[f.edge].outlier);  // a plain edge is never flagged
  EXPECT_EQ(result.edges[f.edge].weight, 1.0);
}

TEST(PoseGraphRobustLoss, HuberBoundsTheFalseClosuresPullButDoesNotRemoveIt) {
  // Why the loop-closure loss of choice here is Cauchy (pose_graph.hpp, Loss).
  auto plain = with_false_closure(Loss::none());
  auto huber = with_false_closure(Loss::huber(1.0));
  plain.graph.optimize(OptimizerOptions{});
  const OptimizeResult result = huber.graph.optimize(OptimizerOptions{});
  const double bent_plain = max_position_gap(poses_of(plain.graph), plain.closed);
  const double bent_huber = max_position_gap(poses_of(huber.graph), huber.closed);
  EXPECT_LT(bent_huber, 0.6 * bent_plain);
  EXPECT_GT(bent_huber, 0.1);
  EXPECT_TRUE(result.edges[huber.edge].outlier);
  EXPECT_LT(result.edges[huber.edge].weight, 0.1);
}

}  // namespace
}  // namespace sensornet::pose_graph

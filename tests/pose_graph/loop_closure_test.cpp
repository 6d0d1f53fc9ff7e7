// Closing the drifting square (square_loop.hpp) with one correct loop closure.
//
// The bound: the heading bias makes the truth inconsistent with the measurements (each of the
// 99 odometry edges is kHeadingBias off), so the least-squares optimum is not the truth but
// spreads that inconsistency over the loop. How far it lies from the truth is a property of
// the cost, not of the optimiser, so we compute it independently: a dense Gauss-Newton over
// the same cost with numeric Jacobians of geometry::between. It puts the optimum 1.5 mm from
// the truth at most; the optimiser must land on it (to a micrometre), hence the 2 mm below.

#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"
#include "square_loop.hpp"

namespace sensornet::pose_graph {
namespace {

using testing::max_heading_gap;
using testing::max_position_gap;

Eigen::Vector3d whitened_error(const Edge& e, const Pose2D& a, const Pose2D& b) {
  const Pose2D seen = geometry::between(a, b);
  const Eigen::Matrix3d l = e.information.llt().matrixU();
  return l * Eigen::Vector3d(seen.x - e.measured.x, seen.y - e.measured.y,
                             geometry::wrap_angle(seen.theta - e.measured.theta));
}

// Gauss-Newton from `start`, node 0 held, all edges with plain least squares.
std::vector<Pose2D> reference_optimum(const PoseGraph& graph, std::vector<Pose2D> x) {
  const auto unknowns = static_cast<Eigen::Index>(3 * (x.size() - 1));
  const auto rows = static_cast<Eigen::Index>(3 * graph.edges());
  auto coordinate = [&](std::size_t node, int k) -> double& {
    return k == 0 ? x[node].x : (k == 1 ? x[node].y : x[node].theta);
  };
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(rows, unknowns);
    Eigen::VectorXd r(rows);
    for (std::size_t i = 0; i < graph.edges(); ++i) {
      const Edge& e = graph.edge(static_cast<EdgeId>(i));
      const auto row = static_cast<Eigen::Index>(3 * i);
      r.segment<3>(row) = whitened_error(e, x[e.from], x[e.to]);
      for (const std::size_t node : {std::size_t{e.from}, std::size_t{e.to}}) {
        if (node == 0) continue;
        for (int k = 0; k < 3; ++k) {
          const double h = 1e-6;
          double& v = coordinate(node, k);
          const double saved = v;
          v = saved + h;
          const Eigen::Vector3d plus = whitened_error(e, x[e.from], x[e.to]);
          v = saved - h;
          const Eigen::Vector3d minus = whitened_error(e, x[e.from], x[e.to]);
          v = saved;
          j.block<3, 1>(row, static_cast<Eigen::Index>(3 * (node - 1)) + k) =
              (plus - minus) / (2.0 * h);
        }
      }
    }
    const Eigen::VectorXd step = (j.transpose() * j).ldlt().solve(-j.transpose() * r);
    for (std::size_t node = 1; node < x.size(); ++node) {
      for (int k = 0; k < 3; ++k) {
        coordinate(node, k) += step(static_cast<Eigen::Index>(3 * (node - 1)) + k);
      }
    }
    if (step.cwiseAbs().maxCoeff() < 1e-12) break;
  }
  return x;
}

TEST(PoseGraphLoopClosure, DriftingSquareClosesToWithinTwoMillimetres) {
  auto loop = testing::drifting_square();
  const auto dead_reckoning = testing::poses_of(loop.graph);
  ASSERT_GT(testing::position_gap(dead_reckoning.back(), loop.truth.back()), 3.0);

  const auto reference = reference_optimum(loop.graph, loop.truth);
  EXPECT_LT(max_position_gap(reference, loop.truth), 0.002);

  const OptimizeResult result = loop.graph.optimize(OptimizerOptions{});
  EXPECT_TRUE(result.summary.converged()) << result.summary.message;
  EXPECT_GT(result.summary.iterations, 0);
  EXPECT_LT(result.summary.final_cost, 1e-3 * result.summary.initial_cost);
  const auto optimised = testing::poses_of(loop.graph);
  EXPECT_EQ(optimised, result.poses);
  EXPECT_LT(max_position_gap(optimised, reference), 1e-6);
  EXPECT_LT(max_heading_gap(optimised, reference), 1e-7);
  EXPECT_LT(max_position_gap(optimised, loop.truth), 0.002);
  EXPECT_EQ(optimised[0], loop.truth[0]);  // fixed

  // Every odometry edge is left about its bias in heading, the closure close to exact.
  ASSERT_EQ(result.edges.size(), loop.graph.edges());
  const EdgeDiagnostics& closure = result.edges[loop.closure];
  EXPECT_LT(closure.chi2, 1.0);
  EXPECT_EQ(closure.weight, 1.0);
  EXPECT_FALSE(closure.outlier);
  RecordProperty("solve_seconds", std::to_string(result.summary.seconds));
}

TEST(PoseGraphLoopClosure, RobustClosureInReachGivesTheSameOptimum) {
  // Huber is quadratic within its scale: once the loop is closed the true closure sits well
  // inside it, so the optimum is the plain one, even starting 3 m out.
  auto plain = testing::drifting_square();
  auto robust = testing::drifting_square(Loss::huber(1.0));
  plain.graph.optimize(OptimizerOptions{});
  const OptimizeResult result = robust.graph.optimize(OptimizerOptions{});
  EXPECT_TRUE(result.summary.converged()) << result.summary.message;
  EXPECT_LT(max_position_gap(testing::poses_of(robust.graph), testing::poses_of(plain.graph)),
            1e-5);
  EXPECT_FALSE(result.edges[robust.closure].outlier);
}

}  // namespace
}  // namespace sensornet::pose_graph

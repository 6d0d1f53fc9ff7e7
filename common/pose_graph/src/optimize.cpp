#include "sensornet/pose_graph/optimize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "edge_error.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::pose_graph {
namespace {

void require_tolerance(double v, const char* name) {
  if (!(std::isfinite(v) && v >= 0.0)) {
    throw std::invalid_argument(std::string("OptimizerOptions.") + name +
                                " must be finite and >= 0, got " + std::to_string(v));
  }
}

std::unique_ptr<ceres::LossFunction> make_loss(const Loss& loss) {
  switch (loss.kind) {
    case LossKind::kHuber: return std::make_unique<ceres::HuberLoss>(loss.scale);
    case LossKind::kCauchy: return std::make_unique<ceres::CauchyLoss>(loss.scale);
    case LossKind::kNone: break;
  }
  return nullptr;
}

double chi2_at(const Edge& edge, const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return (edge.sqrt_information * detail::edge_error(a.data(), b.data(), edge.measured))
      .squaredNorm();
}

EdgeDiagnostics diagnose(const Edge& edge, const std::array<double, 3>& a,
                         const std::array<double, 3>& b) {
  EdgeDiagnostics d;
  d.chi2 = chi2_at(edge, a, b);
  if (const auto loss = make_loss(edge.loss)) {
    double rho[3];
    loss->Evaluate(d.chi2, rho);
    d.weight = rho[1];
    // Both losses leave an edge within `scale` sigmas (nearly) its full weight; beyond it
    // Huber's weight is scale/|r| < 1 and Cauchy's below 1/2.
    d.outlier = d.chi2 > edge.loss.scale * edge.loss.scale;
  }
  return d;
}

ceres::Solver::Options solver_options(const OptimizerOptions& options) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // A 2D pose graph's normal equations are a sparse, banded-plus-loops 3x3 block matrix:
  // Konolige's SPA and Cartographer both factor it with sparse Cholesky.
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  // Eigen's own sparse LDLT: no BLAS underneath, so no BLAS threads to perturb the bits.
  o.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  o.max_num_iterations = options.max_iterations;
  o.function_tolerance = options.function_tolerance;
  o.gradient_tolerance = options.gradient_tolerance;
  o.parameter_tolerance = options.parameter_tolerance;
  o.num_threads = static_cast<int>(options.threads);
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

}  // namespace

void OptimizerOptions::validate() const {
  if (max_iterations < 1) {
    throw std::invalid_argument("OptimizerOptions.max_iterations must be >= 1, got " +
                                std::to_string(max_iterations));
  }
  require_tolerance(function_tolerance, "function_tolerance");
  require_tolerance(gradient_tolerance, "gradient_tolerance");
  require_tolerance(parameter_tolerance, "parameter_tolerance");
  if (threads < 1 || threads > static_cast<unsigned>(std::numeric_limits<int>::max())) {
    throw std::invalid_argument("OptimizerOptions.threads must be >= 1, got " +
                                std::to_string(threads));
  }
}

double edge_chi2(const PoseGraph& graph, EdgeId edge) {
  const Edge& e = graph.edge(edge);
  const Pose2D& a = graph.pose(e.from);
  const Pose2D& b = graph.pose(e.to);
  return chi2_at(e, {a.x, a.y, a.theta}, {b.x, b.y, b.theta});
}

OptimizeResult optimize(const PoseGraph& graph, const OptimizerOptions& options) {
  options.validate();
  const auto& nodes = graph.node_list();
  const auto& edges = graph.edge_list();

  std::vector<std::array<double, 3>> state(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    state[i] = {nodes[i].pose.x, nodes[i].pose.y, nodes[i].pose.theta};
  }

  ceres::Problem problem;  // owns the costs and losses
  std::vector<bool> in_problem(nodes.size(), false);
  for (const Edge& e : edges) {
    if (!e.active) continue;
    problem.AddResidualBlock(new detail::EdgeCost(e), make_loss(e.loss).release(),
                             state[e.from].data(), state[e.to].data());
    in_problem[e.from] = in_problem[e.to] = true;
  }
  bool anchored = false;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (in_problem[i] && nodes[i].fixed) {
      problem.SetParameterBlockConstant(state[i].data());
      anchored = true;
    }
  }
  if (!anchored) {
    const auto first = std::find(in_problem.begin(), in_problem.end(), true);
    if (first != in_problem.end()) {
      problem.SetParameterBlockConstant(
          state[static_cast<std::size_t>(first - in_problem.begin())].data());
    }
  }

  OptimizeResult result;
  OptimizeSummary& summary = result.summary;
  if (problem.NumResidualBlocks() > 0) {
    ceres::Solver::Summary ceres_summary;
    ceres::Solve(solver_options(options), &problem, &ceres_summary);
    summary.iterations = ceres_summary.num_successful_steps + ceres_summary.num_unsuccessful_steps;
    summary.initial_cost = ceres_summary.initial_cost;
    summary.final_cost = ceres_summary.final_cost;
    summary.seconds = ceres_summary.total_time_in_seconds;
    summary.message = ceres_summary.message;
    if (!ceres_summary.IsSolutionUsable()) {
      summary.termination = Termination::kFailed;
      summary.final_cost = summary.initial_cost;
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        state[i] = {nodes[i].pose.x, nodes[i].pose.y, nodes[i].pose.theta};
      }
    } else if (ceres_summary.termination_type == ceres::CONVERGENCE) {
      summary.termination = Termination::kConverged;
    } else {
      summary.termination = Termination::kMaxIterations;
    }
  } else {
    summary.message = "no active edges";
  }

  result.poses.reserve(nodes.size());
  for (const auto& s : state) {
    result.poses.push_back({s[0], s[1], geometry::normalize_angle(s[2])});
  }
  result.edges.reserve(edges.size());
  for (const Edge& e : edges) result.edges.push_back(diagnose(e, state[e.from], state[e.to]));
  return result;
}

}  // namespace sensornet::pose_graph

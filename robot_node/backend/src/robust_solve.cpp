#include "robust_solve.hpp"

#include <algorithm>
#include <cmath>

namespace sensornet::backend {
namespace {

// A copy of `graph` at `poses` with every Cauchy scale multiplied by `factor`; node and
// edge ids are the same (added in the same order).
pose_graph::PoseGraph rescaled(const pose_graph::PoseGraph& graph, const std::vector<Pose2D>& poses,
                               double factor) {
  pose_graph::PoseGraph g;
  for (std::size_t i = 0; i < graph.nodes(); ++i) {
    const pose_graph::Node& n = graph.node_list()[i];
    g.add_node(poses[i], n.kind, n.fixed);
  }
  for (std::size_t i = 0; i < graph.edges(); ++i) {
    const pose_graph::Edge& e = graph.edge_list()[i];
    pose_graph::Loss loss = e.loss;
    if (loss.kind == pose_graph::LossKind::kCauchy) loss.scale *= factor;
    const auto id = g.add_edge(e.from, e.to, e.measured, e.information, loss);
    if (!e.active) g.set_edge_active(id, false);
  }
  return g;
}

}  // namespace

pose_graph::OptimizeResult robust_solve(const pose_graph::PoseGraph& graph,
                                        const std::vector<double>& factors, int iterations,
                                        pose_graph::EdgeId first_new_edge) {
  pose_graph::OptimizerOptions o;
  o.max_iterations = iterations;
  o.threads = 1;  // bit-identical results (see OptimizerOptions::threads)
  // Ceres' own defaults: a relative cost decrease below 1e-6 moves no pose by a tenth of a
  // millimetre in graphs of thousands of nodes, and the stricter 1e-10 cost twice the steps.
  o.function_tolerance = 1e-6;
  o.parameter_tolerance = 1e-8;
  std::vector<Pose2D> poses;
  poses.reserve(graph.nodes());
  for (const pose_graph::Node& n : graph.node_list()) poses.push_back(n.pose);
  // Yang et al. 2020 start GNC at the widest scale the largest residual needs for the
  // surrogate to be convex (a Cauchy loss is convex within its scale), not wider: stages
  // above that only repeat the one below. Most solves add a few closures near the graph's
  // estimate and need the last stage or two, a loop closed after a long drift all of them.
  // Only the edges added since the last solve count: one that solve already weighed and
  // left far off (an outlier, down-weighted) would otherwise restart every later solve at
  // the widest scale.
  double needed = 1.0;
  for (std::size_t i = first_new_edge; i < graph.edges(); ++i) {
    const pose_graph::Edge& e = graph.edge_list()[i];
    if (!e.active || e.loss.kind != pose_graph::LossKind::kCauchy) continue;
    needed = std::max(
        needed,
        std::sqrt(pose_graph::edge_chi2(graph, static_cast<pose_graph::EdgeId>(i))) / e.loss.scale);
  }
  std::size_t first = 0;
  while (first + 1 < factors.size() && factors[first + 1] >= needed) ++first;
  pose_graph::OptimizeResult result;
  double seconds = 0.0;
  int total_iterations = 0;
  for (std::size_t k = first; k < factors.size(); ++k) {
    const double f = factors[k];
    result = pose_graph::optimize(rescaled(graph, poses, f), o);
    seconds += result.summary.seconds;
    total_iterations += result.summary.iterations;
    poses = result.poses;
  }
  result.summary.seconds = seconds;
  result.summary.iterations = total_iterations;
  return result;
}

}  // namespace sensornet::backend

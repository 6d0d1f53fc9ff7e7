#include "sensornet/pose_graph/robust_solve.hpp"

#include <algorithm>
#include <cmath>

namespace sensornet::pose_graph {
namespace {

// A copy of `graph` at `poses` with every Cauchy scale multiplied by `factor`; node and
// edge ids are the same (added in the same order).
PoseGraph rescaled(const PoseGraph& graph, const std::vector<Pose2D>& poses, double factor) {
  PoseGraph g;
  for (std::size_t i = 0; i < graph.nodes(); ++i) {
    const Node& n = graph.node_list()[i];
    g.add_node(poses[i], n.kind, n.fixed);
  }
  for (std::size_t i = 0; i < graph.edges(); ++i) {
    const Edge& e = graph.edge_list()[i];
    Loss loss = e.loss;
    if (loss.kind == LossKind::kCauchy) loss.scale *= factor;
    const auto id = g.add_edge(e.from, e.to, e.measured, e.information, loss);
    if (!e.active) g.set_edge_active(id, false);
  }
  return g;
}

}  // namespace

OptimizeResult robust_solve(const PoseGraph& graph, const std::vector<double>& factors,
                            int iterations, EdgeId first_new_edge) {
  OptimizerOptions o;
  o.max_iterations = iterations;
  o.threads = 1;  // bit-identical results (see OptimizerOptions::threads)
  // Ceres' own defaults: a relative cost decrease below 1e-6 moves no pose by a tenth of a
  // millimetre in graphs of thousands of nodes, and the stricter 1e-10 cost twice the steps.
  o.function_tolerance = 1e-6;
  o.parameter_tolerance = 1e-8;
  std::vector<Pose2D> poses = graph.poses();
  // Yang et al. 2020 start GNC at the widest scale the largest residual needs for the
  // surrogate to be convex (a Cauchy loss is convex within its scale), not wider: stages
  // above that only repeat the one below. Most solves add a few closures near the graph's
  // estimate and need the last stage or two, a loop closed after a long drift all of them.
  // Only the edges added since the last solve count: one that solve already weighed and
  // left far off (an outlier, down-weighted) would otherwise restart every later solve at
  // the widest scale.
  double needed = 1.0;
  for (std::size_t i = first_new_edge; i < graph.edges(); ++i) {
    const Edge& e = graph.edge_list()[i];
    if (!e.active || e.loss.kind != LossKind::kCauchy) continue;
    needed = std::max(needed, std::sqrt(edge_chi2(graph, static_cast<EdgeId>(i))) / e.loss.scale);
  }
  std::size_t first = 0;
  while (first + 1 < factors.size() && factors[first + 1] >= needed) ++first;
  OptimizeResult result;
  double seconds = 0.0;
  int total_iterations = 0;
  for (std::size_t k = first; k < factors.size(); ++k) {
    const double f = factors[k];
    result = optimize(rescaled(graph, poses, f), o);
    seconds += result.summary.seconds;
    total_iterations += result.summary.iterations;
    poses = result.poses;
  }
  result.summary.seconds = seconds;
  result.summary.iterations = total_iterations;
  return result;
}

}  // namespace sensornet::pose_graph

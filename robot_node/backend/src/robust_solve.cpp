#include "robust_solve.hpp"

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
                                        const std::vector<double>& factors, int iterations) {
  pose_graph::OptimizerOptions o;
  o.max_iterations = iterations;
  o.threads = 1;  // bit-identical results (see OptimizerOptions::threads)
  std::vector<Pose2D> poses;
  poses.reserve(graph.nodes());
  for (const pose_graph::Node& n : graph.node_list()) poses.push_back(n.pose);
  pose_graph::OptimizeResult result;
  double seconds = 0.0;
  int total_iterations = 0;
  for (const double f : factors) {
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

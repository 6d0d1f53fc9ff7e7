#include "sensornet/pose_graph/pose_graph.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::pose_graph {
namespace {

bool finite(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

Pose2D normalized(const Pose2D& p) { return {p.x, p.y, geometry::normalize_angle(p.theta)}; }

// The factor Lᵀ of Ω = L Lᵀ, so that |Lᵀ e|² = eᵀ Ω e.
Eigen::Matrix3d sqrt_information(const Eigen::Matrix3d& info, const std::string& edge) {
  if (!info.allFinite()) throw std::invalid_argument(edge + ": information is not finite");
  // Relative, so that callers' rounding in a computed matrix (e.g. Jᵀ Σ⁻¹ J) passes.
  const double tolerance = 1e-9 * info.cwiseAbs().maxCoeff();
  if ((info - info.transpose()).cwiseAbs().maxCoeff() > tolerance) {
    throw std::invalid_argument(edge + ": information is not symmetric");
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (info + info.transpose()));
  // LLT fails on a non-positive pivot: semi-definite matrices are rejected too.
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument(edge + ": information is not positive definite");
  }
  return llt.matrixU();
}

}  // namespace

void PoseGraph::check_node(NodeId id, const char* what) const {
  if (id >= nodes_.size()) {
    throw std::invalid_argument(std::string(what) + ": unknown node id " + std::to_string(id) +
                                " (the graph has " + std::to_string(nodes_.size()) + " nodes)");
  }
}

NodeId PoseGraph::add_node(const Pose2D& initial, NodeKind kind, bool fixed) {
  if (!finite(initial)) throw std::invalid_argument("add_node: initial pose is not finite");
  nodes_.push_back({normalized(initial), kind, fixed});
  return static_cast<NodeId>(nodes_.size() - 1);
}

EdgeId PoseGraph::add_edge(NodeId from, NodeId to, const Pose2D& measured,
                           const Eigen::Matrix3d& information, Loss loss) {
  check_node(from, "add_edge from");
  check_node(to, "add_edge to");
  const std::string name = "add_edge " + std::to_string(from) + " -> " + std::to_string(to);
  if (from == to) throw std::invalid_argument(name + ": self-edge");
  if (!finite(measured)) throw std::invalid_argument(name + ": measured pose is not finite");
  if (loss.robust() && !(std::isfinite(loss.scale) && loss.scale > 0.0)) {
    throw std::invalid_argument(name + ": robust loss scale must be finite and positive");
  }
  Edge e;
  e.from = from;
  e.to = to;
  e.measured = normalized(measured);
  e.sqrt_information = sqrt_information(information, name);
  e.information = 0.5 * (information + information.transpose());
  e.loss = loss;
  edges_.push_back(e);
  return static_cast<EdgeId>(edges_.size() - 1);
}

void PoseGraph::set_pose(NodeId id, const Pose2D& pose) {
  check_node(id, "set_pose");
  if (!finite(pose)) throw std::invalid_argument("set_pose: pose is not finite");
  nodes_[id].pose = normalized(pose);
}

void PoseGraph::set_fixed(NodeId id, bool fixed) {
  check_node(id, "set_fixed");
  nodes_[id].fixed = fixed;
}

std::vector<Pose2D> PoseGraph::poses() const {
  std::vector<Pose2D> p;
  p.reserve(nodes_.size());
  for (const Node& n : nodes_) p.push_back(n.pose);
  return p;
}

void PoseGraph::set_kind(NodeId id, NodeKind kind) {
  check_node(id, "set_kind");
  nodes_[id].kind = kind;
}

void PoseGraph::set_edge_loss(EdgeId id, Loss loss) {
  edge(id);  // throws on an unknown id
  if (loss.robust() && !(std::isfinite(loss.scale) && loss.scale > 0.0)) {
    throw std::invalid_argument(
        "PoseGraph::set_edge_loss: robust loss scale must be finite and positive");
  }
  edges_[id].loss = loss;
}

void PoseGraph::set_edge_active(EdgeId id, bool active) {
  edge(id);  // throws on an unknown id
  edges_[id].active = active;
}

const Node& PoseGraph::node(NodeId id) const {
  check_node(id, "node");
  return nodes_[id];
}

const Edge& PoseGraph::edge(EdgeId id) const {
  if (id >= edges_.size()) {
    throw std::invalid_argument("edge: unknown edge id " + std::to_string(id) + " (the graph has " +
                                std::to_string(edges_.size()) + " edges)");
  }
  return edges_[id];
}

OptimizeResult PoseGraph::optimize(const OptimizerOptions& options) {
  OptimizeResult result = pose_graph::optimize(*this, options);
  apply(result);
  return result;
}

}  // namespace sensornet::pose_graph

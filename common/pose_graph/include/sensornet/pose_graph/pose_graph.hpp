#pragma once
// A 2D pose graph: nodes are SE(2) poses in one world frame, edges relative-pose constraints
// between two nodes with an information matrix and a loss (Konolige et al., IROS 2010; Hess et
// al., ICRA 2016, section V). Generic over what the nodes are: the caller tags each with a
// NodeKind of its own (scan, submap, fixed sensor, ...). A plain value type: copying it is the
// snapshot a background optimisation works on.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sensornet/messages/common.hpp"
#include "sensornet/pose_graph/optimize.hpp"

namespace sensornet::pose_graph {

// Dense, in order of addition from 0; never reused.
using NodeId = std::uint32_t;
using EdgeId = std::uint32_t;
// The caller's own tag (the graph does not interpret it).
using NodeKind = std::uint16_t;

enum class LossKind {
  kNone,    // plain least squares: odometry, consecutive scan matches
  kHuber,   // quadratic up to chi2 = scale², linear beyond (Ceres' HuberLoss)
  kCauchy,  // ρ(s) = scale² log(1 + s / scale²): a far outlier's pull fades towards zero
};

// scale is in whitened units (standard deviations of the edge's own information): a loop
// closure more than `scale` sigmas off is treated as a possible outlier. Robust losses are for
// loop closures, where one false match must not wreck the graph. Huber's pull never fades, so
// it closes a loop however far the estimate has drifted, but a far outlier keeps pulling with
// a bounded force: on a loop whose nodes are much less certain relative to each other than the
// closure claims, that still bends the graph (the robust-loss test: a metre). Cauchy's pull fades
// with distance, so it does reject a false closure, and equally ignores a true one that arrives
// many sigmas off: optimise often enough that true closures meet a nearly corrected graph.
struct Loss {
  LossKind kind = LossKind::kNone;
  double scale = 1.0;
  static Loss none() { return {}; }
  static Loss huber(double scale) { return {LossKind::kHuber, scale}; }
  static Loss cauchy(double scale) { return {LossKind::kCauchy, scale}; }
  bool robust() const { return kind != LossKind::kNone; }
};

struct Node {
  Pose2D pose;
  NodeKind kind = 0;
  bool fixed = false;
};

// `measured` is node `to`'s pose in the frame of node `from`. The error at poses a (from), b
// (to) is Konolige's e = [R(a.theta)ᵀ (b.xy - a.xy) - measured.xy; wrap(b.theta - a.theta -
// measured.theta)], in the from-node's frame, the frame `information` (over x, y, theta) is in.
struct Edge {
  NodeId from = 0;
  NodeId to = 0;
  Pose2D measured;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();  // Lᵀ, with Ω = L Lᵀ
  Loss loss;
  bool active = true;  // inactive edges are kept (ids stay stable) but not optimised
};

class PoseGraph {
 public:
  // Throws std::invalid_argument on a non-finite pose. Headings are kept in (-pi, pi].
  NodeId add_node(const Pose2D& initial, NodeKind kind = 0, bool fixed = false);
  // Throws std::invalid_argument on an unknown node id, a self-edge, a non-finite measurement,
  // an information matrix that is not finite, symmetric and positive definite, or a robust
  // loss whose scale is not finite and positive.
  EdgeId add_edge(NodeId from, NodeId to, const Pose2D& measured,
                  const Eigen::Matrix3d& information, Loss loss = Loss::none());

  void set_pose(NodeId id, const Pose2D& pose);
  void set_fixed(NodeId id, bool fixed);
  void set_kind(NodeId id, NodeKind kind);
  // Throws std::invalid_argument as add_edge does for a robust loss's scale.
  void set_edge_loss(EdgeId id, Loss loss);
  // E.g. to drop a loop closure the last optimisation reported as an outlier.
  void set_edge_active(EdgeId id, bool active);

  const Node& node(NodeId id) const;
  const Pose2D& pose(NodeId id) const { return node(id).pose; }
  const Edge& edge(EdgeId id) const;
  std::size_t nodes() const { return nodes_.size(); }
  std::size_t edges() const { return edges_.size(); }
  const std::vector<Node>& node_list() const { return nodes_; }
  const std::vector<Edge>& edge_list() const { return edges_; }
  // Every node's pose, by NodeId.
  std::vector<Pose2D> poses() const;

  // Optimises in place: pose_graph::optimize(*this, options), then apply().
  OptimizeResult optimize(const OptimizerOptions& options);

  // Takes the poses of a result computed on a snapshot of this graph (a copy made earlier;
  // this graph may have grown since, but must not have been rebuilt). Nodes that are fixed
  // now are never moved. Nodes of the snapshot take their optimised pose (over any set_pose made
  // meanwhile). A node added since
  // the snapshot is moved rigidly with an anchor:
  //   - the new nodes fall into groups connected by active edges among themselves (fixed
  //     nodes do not connect);
  //   - a group's anchor is the highest-id snapshot node joined to the group by an active
  //     edge (its nearest optimised predecessor: for a front end's chain, the last node the
  //     optimisation saw);
  //   - every node n of the group becomes C ⊕ n, with C = optimised(anchor) ⊕ ⊖current(anchor)
  //     the anchor's correction, so each node's pose relative to its anchor, and the group's
  //     shape, are what they were before. A group with no anchor, or whose anchor is fixed
  //     now (it does not move), stays where it is.
  // Throws std::invalid_argument if the result has more poses than this graph has nodes.
  void apply(const OptimizeResult& result);

 private:
  void check_node(NodeId id, const char* what) const;

  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
};

// eᵀ Ω e of `edge` at the graph's current poses (whatever its loss or active flag).
double edge_chi2(const PoseGraph& graph, EdgeId edge);

}  // namespace sensornet::pose_graph

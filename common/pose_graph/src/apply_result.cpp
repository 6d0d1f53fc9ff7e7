// PoseGraph::apply: bringing a background optimisation's result back into a graph that kept
// growing meanwhile (the rule is documented in pose_graph.hpp). Moving each new group rigidly
// with its anchor keeps what the front end measured since the snapshot (odometry, scan
// matches relative to the last optimised node) intact until the next optimisation sees it.

#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::pose_graph {
namespace {

// Union-find over the nodes added since the snapshot, indexed from 0.
class Groups {
 public:
  explicit Groups(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t root(std::size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  // The lower root wins, so the grouping does not depend on the order edges come in.
  void join(std::size_t a, std::size_t b) {
    a = root(a);
    b = root(b);
    if (a < b) parent_[b] = a;
    if (b < a) parent_[a] = b;
  }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace

void PoseGraph::apply(const OptimizeResult& result) {
  const std::size_t known = result.poses.size();
  if (known > nodes_.size()) {
    throw std::invalid_argument("apply: the result has " + std::to_string(known) +
                                " poses, the graph only " + std::to_string(nodes_.size()) +
                                " nodes (a result of another graph?)");
  }
  const std::size_t added = nodes_.size() - known;
  auto movable_new = [&](NodeId id) { return id >= known && !nodes_[id].fixed; };

  Groups groups(added);
  for (const Edge& e : edges_) {
    if (e.active && movable_new(e.from) && movable_new(e.to))
      groups.join(e.from - known, e.to - known);
  }
  std::vector<std::optional<NodeId>> anchor(added);
  for (const Edge& e : edges_) {
    if (!e.active) continue;
    for (const auto& [snap, fresh] : {std::pair{e.from, e.to}, std::pair{e.to, e.from}}) {
      if (snap >= known || !movable_new(fresh)) continue;
      auto& a = anchor[groups.root(fresh - known)];
      if (!a || *a < snap) a = snap;
    }
  }

  auto target = [&](NodeId id) { return nodes_[id].fixed ? nodes_[id].pose : result.poses[id]; };
  // Corrections first: they are relative to the poses before this call.
  std::vector<std::optional<Pose2D>> correction(added);
  for (std::size_t g = 0; g < added; ++g) {
    if (anchor[g]) {
      correction[g] =
          geometry::compose(target(*anchor[g]), geometry::inverse(nodes_[*anchor[g]].pose));
    }
  }
  for (NodeId id = 0; id < known; ++id) nodes_[id].pose = target(id);
  for (std::size_t i = 0; i < added; ++i) {
    const NodeId id = static_cast<NodeId>(known + i);
    if (nodes_[id].fixed) continue;
    if (const auto& c = correction[groups.root(i)])
      nodes_[id].pose = geometry::compose(*c, nodes_[id].pose);
  }
}

}  // namespace sensornet::pose_graph

#include "sensornet/pose_graph/graph_message.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace sensornet::pose_graph {

RobotGraph to_message(const PoseGraph& graph, std::vector<uint32_t> submap_nodes) {
  RobotGraph m;
  m.nodes.reserve(graph.nodes());
  for (const Node& n : graph.node_list()) m.nodes.push_back({n.pose, n.kind, n.fixed});
  m.edges.reserve(graph.edges());
  for (const Edge& e : graph.edge_list()) {
    GraphEdge& out = m.edges.emplace_back();
    out.from = e.from;
    out.to = e.to;
    out.measured = e.measured;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        out.information[static_cast<std::size_t>(r * 3 + c)] = e.information(r, c);
    out.loss = static_cast<uint8_t>(e.loss.kind);
    out.loss_scale = e.loss.scale;
    out.active = e.active;
  }
  m.submap_nodes = std::move(submap_nodes);
  return m;
}

PoseGraph from_message(const RobotGraph& message) {
  PoseGraph graph;
  for (const GraphNode& n : message.nodes) graph.add_node(n.pose, n.kind, n.fixed);
  for (std::size_t i = 0; i < message.edges.size(); ++i) {
    const GraphEdge& e = message.edges[i];
    if (e.loss > static_cast<uint8_t>(LossKind::kCauchy))
      throw std::invalid_argument("from_message: edge " + std::to_string(i) + ": loss kind " +
                                  std::to_string(e.loss) + " (0 none, 1 Huber, 2 Cauchy)");
    Eigen::Matrix3d information;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        information(r, c) = e.information[static_cast<std::size_t>(r * 3 + c)];
    const EdgeId id = graph.add_edge(e.from, e.to, e.measured, information,
                                     Loss{static_cast<LossKind>(e.loss), e.loss_scale});
    if (!e.active) graph.set_edge_active(id, false);
  }
  return graph;
}

}  // namespace sensornet::pose_graph

#pragma once
// A pose graph as a RobotGraph message (sensornet/robot/graph) and back: robot_node sends
// its back end's graph, fusion_server rebuilds it to join the fixed sensors into it. No
// DDS: the message is the plain struct.

#include <cstdint>
#include <vector>

#include "sensornet/messages/robot_graph.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::pose_graph {

// Every node (its id its index) and every edge, inactive ones included (edge ids stay
// stable), with `submap_nodes` as given. The header, robot_id and revision are the
// caller's to set.
RobotGraph to_message(const PoseGraph& graph, std::vector<uint32_t> submap_nodes = {});

// The graph a message describes, node for node and edge for edge. Throws
// std::invalid_argument for what PoseGraph::add_node or add_edge refuse (non-finite values,
// an edge to a node it does not have, a self-edge, information that is not symmetric
// positive definite, a robust loss's bad scale) and for an unknown loss kind. The header,
// robot_id, revision and submap_nodes are not part of a PoseGraph.
PoseGraph from_message(const RobotGraph& message);

}  // namespace sensornet::pose_graph

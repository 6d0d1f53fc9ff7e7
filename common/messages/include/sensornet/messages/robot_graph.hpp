#pragma once
// The robot's SLAM back end as a pose graph (robot_node's submap back end,
// backend/submap_backend.hpp): every node and every edge after its latest optimisation, so
// that fusion_server can add the fixed sensors to it and solve the two together
// (fusion/joint_graph.hpp: map joining). The finished submaps' grids travel on their own
// topic (sensornet/robot/submap: one OccupancyGrid each, in the submap node's frame, map_id
// "<robot_id>/submap/<node>"), sent once when a submap is finished: they never change.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet {

// A node of the graph; its id is its index in RobotGraph::nodes.
struct GraphNode {
  Pose2D pose;        // in the robot's map frame
  uint16_t kind = 0;  // the back end's kind (SubmapBackend: 1 a scan, 2 a submap)
  bool fixed = false;
  bool operator==(const GraphNode&) const = default;
};

// A constraint: `to`'s pose in `from`'s frame, with its information (inverse covariance).
struct GraphEdge {
  uint32_t from = 0;
  uint32_t to = 0;
  Pose2D measured;
  std::array<double, 9> information{};  // row-major 3x3 over (x, y, theta)
  uint8_t loss = 0;                     // 0 none (least squares), 1 Huber, 2 Cauchy
  double loss_scale = 1.0;              // whitened sigmas (the robust loss's scale)
  bool active = true;                   // false: kept for its id, not optimised
  bool operator==(const GraphEdge&) const = default;
};

struct RobotGraph {
  Header header;          // frame_id: the robot's map frame; stamp: the newest scan in it
  std::string robot_id;   // the key
  uint64_t revision = 0;  // grows with every optimisation the node poses reflect
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;
  std::vector<uint32_t> submap_nodes;  // the finished submaps' nodes, oldest first
  bool operator==(const RobotGraph&) const = default;
};

}  // namespace sensornet

#pragma once
// A pose graph as a g2o file (R. Kümmerle et al., "g2o: a general framework for graph
// optimization", ICRA 2011): VERTEX_SE2 id x y theta, EDGE_SE2 from to dx dy dtheta and the
// upper triangle of the information matrix (xx xy xt yy yt tt), FIX id. What g2o has no
// record for (a node's kind, an edge's robust loss, an inactive edge) goes into comment
// lines (`# sensornet node_kind ID KIND`, `# sensornet edge_loss INDEX none|huber|cauchy
// SCALE active|inactive`) that g2o's own tools skip, so the file opens in g2o_viewer and
// reads back here as the same graph. Numbers are written with 17 significant digits.

#include <iosfwd>
#include <string>

#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::pose_graph {

void write_g2o(const PoseGraph& graph, std::ostream& out);

// Vertex ids must be 0, 1, 2, ... in order (as write_g2o writes them). Throws
// std::runtime_error naming `source` and the line for anything else it cannot read.
PoseGraph read_g2o(std::istream& in, const std::string& source);

}  // namespace sensornet::pose_graph

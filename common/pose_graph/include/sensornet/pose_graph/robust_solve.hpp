#pragma once
// A robust solve: sparse pose adjustment (optimize.hpp) under graduated non-convexity of
// the Cauchy edges' loss (H. Yang, P. Antonante, V. Tzoumas, L. Carlone, "Graduated
// non-convexity for robust spatial perception", RA-L 2020). robot_node's back end solves its
// loop closures with it, fusion_server's joint graph its sensor edges.

#include <vector>

#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::pose_graph {

// Solves `graph` once per factor, the Cauchy edges' scale multiplied by it, each stage
// starting from the previous one's poses. The stages start at the smallest factor that
// holds every Cauchy edge from id `first_new_edge` on within its scale at the graph's
// poses (0: every edge). The result is the last stage's, on `graph` as it is (its
// diagnostics judge the edges by their own losses); summary.seconds and iterations add up
// every stage. `factors` must be decreasing and end with 1.
OptimizeResult robust_solve(const PoseGraph& graph, const std::vector<double>& factors,
                            int iterations, EdgeId first_new_edge = 0);

}  // namespace sensornet::pose_graph

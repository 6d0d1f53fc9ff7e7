#pragma once
// The back end's solve: sparse pose adjustment (sensornet_pose_graph) under graduated
// non-convexity of the closures' Cauchy loss (see BackendOptions::gnc_scale_factors).

#include <vector>

#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::backend {

// Solves `graph` once per factor, the Cauchy edges' scale multiplied by it, each stage
// starting from the previous one's poses. The stages start at the smallest factor that
// holds every Cauchy edge from id `first_new_edge` on within its scale at the graph's
// poses (0: every edge). The result is the last stage's, on `graph` as it is (its
// diagnostics judge the edges by their own losses); summary.seconds and iterations add up
// every stage. `factors` must be decreasing and end with 1.
pose_graph::OptimizeResult robust_solve(const pose_graph::PoseGraph& graph,
                                        const std::vector<double>& factors, int iterations,
                                        pose_graph::EdgeId first_new_edge = 0);

}  // namespace sensornet::backend

#pragma once
// Sparse pose adjustment of a PoseGraph (Konolige et al., "Efficient sparse pose adjustment
// for 2D mapping", IROS 2010; as in Hess et al., "Real-time loop closure in 2D LIDAR SLAM",
// ICRA 2016, section V): Levenberg-Marquardt over every free node's (x, y, theta), solved
// with Ceres' sparse normal Cholesky.

#include <cstddef>
#include <string>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet::pose_graph {

class PoseGraph;

struct OptimizerOptions {
  int max_iterations = 50;
  // Ceres' stopping rules: relative cost decrease, max-norm of the gradient, relative step.
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
  // Ceres' residual and Jacobian evaluation threads. Ceres adds up the cost and the gradient
  // in per-thread partial sums, so with more than one thread the poses are not bit-identical
  // to a 1-thread run (measured: up to ~1e-9 m apart after 50 iterations on 2000 nodes), nor
  // guaranteed identical from run to run. 1 is. A 2D graph's solve is mostly the sparse
  // Cholesky, which Ceres runs on one thread anyway, so more threads gain little.
  unsigned threads = 1;

  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

enum class Termination {
  kConverged,      // one of the tolerances was met
  kMaxIterations,  // stopped at max_iterations; the poses are usable, only not final
  kFailed,         // the solver failed; the poses are the initial ones
};

struct OptimizeSummary {
  int iterations = 0;  // Levenberg-Marquardt steps tried (accepted or not)
  // ½ Σ ρ(chi2) over the active edges, before and after (ρ the edge's loss).
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double seconds = 0.0;  // wall clock of the solve, for reports only
  Termination termination = Termination::kConverged;
  std::string message;  // Ceres' reason for stopping
  bool converged() const { return termination == Termination::kConverged; }
};

// One edge at the result's poses. e is the edge's error (see PoseGraph::add_edge).
struct EdgeDiagnostics {
  double chi2 = 0.0;     // eᵀ Ω e: the squared whitened residual
  double weight = 1.0;   // ρ'(chi2): the weight the loss left the edge (1: full, none: always 1)
  bool outlier = false;  // a robust edge with chi2 > scale²: the loss down-weighted it
};

struct OptimizeResult {
  OptimizeSummary summary;
  std::vector<Pose2D> poses;           // by NodeId, every node of the optimised graph
  std::vector<EdgeDiagnostics> edges;  // by EdgeId, every edge (inactive ones too)
};

// Optimises a copy: `graph` is not changed, so this can run on a snapshot in a background
// thread while the live graph grows; PoseGraph::apply brings the result back. Nodes whose
// fixed flag is set keep their pose. With no fixed node among those the edges reach, the
// lowest-id such node is held (the gauge: a graph of relative constraints fixes no origin).
// The same graph and options give bit-identical results (with threads = 1, see above).
OptimizeResult optimize(const PoseGraph& graph, const OptimizerOptions& options);

}  // namespace sensornet::pose_graph

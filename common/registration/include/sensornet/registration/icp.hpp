#pragma once
// 2D ICP refinement: point-to-line (default) or point-to-point.
//
// Point-to-line after A. Censi, "An ICP variant using a point-to-line metric", ICRA 2008:
// each source point, moved by the current pose, is paired with its nearest target point,
// and the error is its distance to the target's local line through that point. Unlike
// Censi's PL-ICP (line through the two nearest points of an ordered scan, exact
// constrained minimization), the line here is the PCA fit of the target point's k nearest
// neighbours within a radius (this works for ordered scans and unordered map points
// alike), and each iteration takes one Gauss-Newton step on (x, y, theta) from the 3x3
// normal equations of the linearized point-to-line error. Point-to-point uses the closed
// form weighted 2D Procrustes solution per iteration.
//
// Per iteration: correspondences by nearest neighbour within the current maximum
// correspondence distance (a schedule: start large, shrink geometrically to a floor);
// trimming keeps the closest trim_fraction of them while the distance is above the floor
// (trim_fraction_at_floor once at it: trimming to the end drops the sparse far points,
// which carry the rotation, and measurably left fixed points ~0.3 deg off on the csm
// data; trimming by the point-to-line residual instead was worse); a robust kernel (Huber /
// Cauchy / none) weights the residuals.
//
// Coarse rotation search (off by default; on for the csm protocol): plain ICP does not
// reliably recover 45 degrees. The search is translation-invariant, in the spirit of the
// GPM step of the csm reference matcher: histograms of the local line orientations
// (mod pi) of source and target are circularly cross-correlated; the best peaks within
// +-max_rotation of the initial heading, plus the initial heading itself, each seed a full
// ICP, and the result with the most inliers (then the lowest RMS) wins.
//
// Covariance: the Hessian approximation sigma^2 (J^T W J)^-1 at the final pose, sigma^2
// the weighted residual variance (sum w r^2 / (n - 3)); not Censi's 2007 closed-form
// estimate (which also accounts for the correspondence dependence on the pose).
//
// Degeneracy: ratio of the smallest to the largest eigenvalue of J^T W J at the final
// pose, with the rotation column scaled by the RMS lever arm of the inliers so that it is
// in metres like the translation columns (1: isotropic constraint; ~0: a direction is
// unconstrained, e.g. a corridor along its axis).

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet::registration {

enum class IcpMetric { kPointToLine, kPointToPoint };
enum class RobustKernel { kNone, kHuber, kCauchy };

struct RotationSearchOptions {
  bool enabled = false;
  double max_rotation = 50.0 * 3.14159265358979323846 / 180.0;  // rad, |candidate - initial|
  std::size_t histogram_bins = 360;                             // over [0, pi)
  double smoothing_bins = 1.5;  // sigma of the circular Gaussian smoothing, in bins
  std::size_t candidates = 3;   // correlation peaks tried besides the initial heading
};

struct IcpOptions {
  IcpMetric metric = IcpMetric::kPointToLine;
  int max_iterations = 50;
  double translation_epsilon = 1e-5;  // m: converged when the step is below both
  double rotation_epsilon = 1e-6;     // rad
  // Correspondence distance schedule: d_k = max(min, start * decay^k). When the step falls
  // below the epsilons before d reaches the floor, d jumps to the floor.
  double max_correspondence_distance = 0.5;  // m, first iteration
  double min_correspondence_distance = 0.1;  // m, floor
  double correspondence_distance_decay = 0.7;
  double trim_fraction = 0.9;           // keep this fraction of the correspondences, best first,
                                        // while the distance is above the floor
  double trim_fraction_at_floor = 1.0;  // the same once at the floor (and for the result)
  RobustKernel kernel = RobustKernel::kHuber;
  double kernel_scale = 0.05;  // m
  // Target normals: PCA of up to normal_neighbours nearest points (the point included)
  // within normal_radius; rejected when fewer than 3 or when the neighbourhood is not
  // line-like (smallest / largest eigenvalue above normal_max_eigen_ratio).
  std::size_t normal_neighbours = 5;
  double normal_radius = 0.3;  // m
  double normal_max_eigen_ratio = 0.1;
  double grid_cell_size = 0.1;           // m, nearest-neighbour grid
  std::size_t min_correspondences = 10;  // fewer: stop, not converged
  RotationSearchOptions rotation_search;
  // A prior on the pose, centred on the initial pose (point-to-line only), information P
  // (row-major x, y, theta) in the units of the normal equations J^T W J: the prior's
  // inverse covariance times the variance of one residual. Directions the points constrain
  // less than P does (a corridor's axis) are degenerate: the pose stays at the prior there
  // instead of letting the tilt of a few normals slide it along; in the others the points
  // alone decide (Zhang et al. 2016, see icp.cpp). All zero (the default): no prior.
  std::array<double, 9> prior_information{};

  // Throws std::invalid_argument naming the offending field.
  void validate() const;
};

struct IcpResult {
  Pose2D pose;  // source -> target: target_point = transform(pose, source_point)
  int iterations = 0;
  double rms_error = 0.0;   // of the final inliers (point-to-line or point-to-point), m
  std::size_t inliers = 0;  // final correspondences kept (within the floor distance, trimmed)
  bool converged = false;
  std::array<double, 9> covariance{};  // row-major (x, y, theta), Hessian approximation
  // J^T W J of the final residuals, row-major (x, y, theta): the shape of what the match
  // constrains, without the residual-variance scale of `covariance`. Neither includes the
  // prior: they say what the points constrain.
  std::array<double, 9> normal_matrix{};
  double degeneracy = 0.0;              // lambda_min / lambda_max of scaled J^T W J
  std::size_t rotation_candidates = 1;  // ICP runs (1 without rotation search)
};

// Throws std::invalid_argument for invalid options. Empty or too small inputs give a
// result with converged == false and pose == initial.
IcpResult icp_point_to_line(const std::vector<Point2D>& source, const std::vector<Point2D>& target,
                            const Pose2D& initial, const IcpOptions& options = {});

// Unit normals of points from their neighbourhoods (see IcpOptions); valid[i] false when
// rejected. Exposed for tests and for callers that want to inspect map structure.
struct PointNormals {
  std::vector<Point2D> normals;
  std::vector<bool> valid;
};
PointNormals estimate_normals(const std::vector<Point2D>& points, const IcpOptions& options = {});

// A target prepared once for many ICP runs: its nearest-neighbour index and, for
// point-to-line, its normals, each fitted when a run first needs it (a refinement touches
// the few hundred target points near the source, not the thousands of a map). A map that
// grows a few points per scan (a SLAM submap) adds them with add(): the normals whose
// neighbourhood the new points enter are fitted again when next needed, and the target
// stays exactly the one built from all its points at once (same index order, same
// normals), so results do not depend on how it was built. Building the normals of a
// submap's thousands of points at every scan was a third of robot_node's time on the raw
// Intel log. Not for concurrent runs: the normals are filled in as runs go.
class IcpTarget {
 public:
  // Uses options' metric, normal_* and grid_cell_size (the same fields every run against
  // it must have). Throws std::invalid_argument for invalid options or a non-finite point.
  IcpTarget(const std::vector<Point2D>& points, const IcpOptions& options);
  IcpTarget(const IcpTarget&) = delete;
  IcpTarget& operator=(const IcpTarget&) = delete;
  ~IcpTarget();

  void add(const std::vector<Point2D>& points);

  const std::vector<Point2D>& points() const;
  const PointNormals& normals() const;
  // How well `source` at `pose` lies on the target: the mean over the source points of
  // exp(-d^2 / 2 sigma^2), d the distance to the nearest target point (0 beyond 3 sigma).
  // 1: every point on a target point. The correlative score of Olson 2009 ("Real-time
  // correlative scan matching") with a Gaussian of the target's own point spacing, for
  // telling apart ICP results that started in different basins (ICP's inlier count and
  // RMS reward a match that pairs few points well).
  double likelihood(const std::vector<Point2D>& source, const Pose2D& pose, double sigma) const;
  // Throws std::invalid_argument when options differ from the target's in a field above.
  void check_compatible(const IcpOptions& options) const;

 private:
  friend IcpResult icp_point_to_line(const std::vector<Point2D>& source, const IcpTarget& target,
                                     const Pose2D& initial, const IcpOptions& options);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The same as icp_point_to_line(source, target.points(), ...), against a prepared target.
// Throws std::invalid_argument for invalid or incompatible options.
IcpResult icp_point_to_line(const std::vector<Point2D>& source, const IcpTarget& target,
                            const Pose2D& initial, const IcpOptions& options = {});

}  // namespace sensornet::registration

#pragma once
// PCL's registration as an alternate 2D ICP backend (the baseline of
// bench/registration/icp_bench.cpp; the default backend is ours, icp_point_to_line, see
// docs/benchmarks.md section (iii)). PCL stays inside src/pcl_icp.cpp: this header does
// not include it, so callers need neither PCL's headers nor its warnings.
//
// Variants (all 2D: points become pcl::PointXYZ with z = 0, the result's 4x4 is read back
// as x, y and the yaw):
//   kIcp: pcl::IterativeClosestPoint, point-to-point (P. J. Besl, N. D. McKay, "A method
//     for registration of 3-D shapes", IEEE PAMI 14(2), 1992), with
//     pcl::registration::TransformationEstimation2D as its solver: the closed-form
//     (SVD) estimate restricted to x, y and yaw, so the 3D solver's free z, roll and pitch
//     (unconstrained by planar points) cannot drift.
//   kIcpPointToPlane: pcl::IterativeClosestPointWithNormals with
//     TransformationEstimationPointToPlane (Levenberg-Marquardt) over
//     pcl::registration::WarpPointRigid3D, i.e. x, y and yaw only. Target normals are
//     in-plane (nx, ny, 0) from estimate_normals() of icp.hpp (the same normals as ours;
//     target points without a valid normal get a zero normal, i.e. no residual, as ours
//     skips them; leaving them out instead made their source counterparts pair with wrong
//     neighbours: 6 % success on the csm protocol), so point-to-plane against
//     vertical planes through the scan is point-to-line in 2D (Y. Chen, G. Medioni,
//     "Object modelling by registration of multiple range images", IVC 10(3), 1992).
//     PCL's default linearized solver (PointToPlaneLLS) is 6-DoF and singular on planar
//     data, hence the LM solver with the 3-DoF warp (in double: its numerical Jacobian).
//
// PCL's k-d tree (FLANN, libpcl_kdtree) opens an OpenMP parallel region for every query,
// even a single-threaded one; on the benchmark machine libgomp is a large part of PCL's
// time. That is PCL as shipped (Debian 12's libpcl-dev 1.13) and is left as it is.
//   kGicp: pcl::GeneralizedIterativeClosestPoint (A. Segal, D. Haehnel, S. Thrun,
//     "Generalized-ICP", RSS 2009), plane-to-plane. PCL has no 2D GICP; its own
//     covariances from the 3D k nearest neighbours put the near-zero variance on z for
//     planar points (the plane z = 0), which turns the metric into point-to-point in xy.
//     The covariances are set explicitly instead (setSourceCovariances /
//     setTargetCovariances), per point from the in-plane PCA of estimate_normals(): the
//     paper's plane-to-plane form U diag(1, 1, epsilon) U^T with U = (line direction, z,
//     in-plane normal), i.e. vertical planes through the scan lines; points without a
//     valid normal get the identity (point-like). The BFGS optimizer is 6-DoF, but with
//     z = 0 everywhere and these block-diagonal covariances the gradient in z, roll and
//     pitch is zero, so it stays in the plane; the yaw is read back from the 4x4 anyway.
//
// None of the variants has a rotation search: a rotation beyond the basin of attraction of
// ICP (the csm protocol goes to 45 degrees) is not recovered.

#include <cstddef>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/registration/icp.hpp"

namespace sensornet::registration {

enum class PclVariant { kIcp, kIcpPointToPlane, kGicp };

// "icp", "icp-point-to-plane", "gicp".
const char* to_string(PclVariant variant);

struct PclIcpOptions {
  PclVariant variant = PclVariant::kIcp;
  int max_iterations = 50;                   // ICP iterations (outer, for GICP)
  double max_correspondence_distance = 1.0;  // m, fixed (PCL has no schedule)
  // PCL's convergence thresholds, passed as they are. ICP and point-to-plane
  // (DefaultConvergenceCriteria): transformation_epsilon bounds the squared translation of
  // one iteration's step (m^2), rotation_epsilon the cosine of its rotation (converged when
  // the cosine is above it and the translation below; 0 = PCL's rule,
  // 1 - transformation_epsilon); euclidean_fitness_epsilon bounds the relative change of
  // the mean squared correspondence distance. GICP stops when no element of the 4x4
  // changed by more than gicp_translation_epsilon (translation column, m) and
  // gicp_rotation_epsilon (rotation block) in one iteration (PCL's defaults: 5e-4, 2e-3).
  double transformation_epsilon = 1e-10;  // m^2: a step below 10 um
  double rotation_epsilon = 0.0;
  double euclidean_fitness_epsilon = 1e-8;
  double gicp_translation_epsilon = 1e-5;  // m
  double gicp_rotation_epsilon = 1e-5;
  // Normals (kIcpPointToPlane) and GICP covariances: estimate_normals() with these.
  std::size_t normal_neighbours = 5;
  double normal_radius = 0.3;  // m
  double normal_max_eigen_ratio = 0.1;
  double gicp_epsilon = 1e-3;          // GICP: variance along the normal (PCL's default)
  int gicp_optimizer_iterations = 20;  // GICP: BFGS iterations per outer iteration
  // Result: inliers / rms_error count the source points whose nearest target point is
  // within this distance at the final pose (0: max_correspondence_distance).
  double inlier_distance = 0.1;  // m

  // Throws std::invalid_argument naming the offending field.
  void validate() const;
};

// Registers source to target from `initial` with PCL (source -> target, as
// icp_point_to_line). The result: pose from the final 4x4; iterations = PCL's
// nr_iterations_; converged = PCL's hasConverged() (GICP also reports it when it stopped
// at max_iterations); rms_error and inliers point-to-point within inlier_distance;
// covariance, degeneracy: not estimated (zero); rotation_candidates = 1. Empty or too
// small inputs (fewer than 3 points) give converged == false and pose == initial.
// Throws std::invalid_argument for invalid options.
IcpResult icp_pcl(const std::vector<Point2D>& source, const std::vector<Point2D>& target,
                  const Pose2D& initial, const PclIcpOptions& options = {});

}  // namespace sensornet::registration

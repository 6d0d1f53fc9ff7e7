#pragma once
// Trajectory error metrics over paired poses (est[i] is paired with ref[i]).
//
// ATE: the best rigid 2D transform (rotation + translation, no scale) that maps the EST
// positions onto the REF positions in the least-squares sense, in closed form (Horn 1987,
// "Closed-form solution of absolute orientation using unit quaternions"; Umeyama 1991,
// "Least-squares estimation of transformation parameters between two point patterns",
// with the scale fixed to 1 — in 2D the rotation is atan2 of the summed cross and dot
// products of the centred point sets), then statistics of the position errors.
//
// RPE: the relation-based metric of Kümmerle et al. 2009, "On measuring the accuracy of
// SLAM algorithms": for every pair (i, i+k) the relative motion d = x_i^-1 * x_{i+k} is
// compared, e = d_ref^-1 * d_est; translation error |t(e)|, rotation error |wrap(theta(e))|.
// It needs no alignment.

#include <cstddef>
#include <span>

#include "sensornet/eval/trajectory.hpp"

namespace sensornet::eval {

// Wraps an angle to (-pi, pi] (geometry::wrap_angle).
double wrap_angle(double radians) noexcept;

// p' = R(theta) p + (tx, ty); a pose's heading becomes heading + theta.
struct Rigid2 {
  double theta = 0.0;  // rad
  double tx = 0.0;
  double ty = 0.0;
  StampedPose apply(const StampedPose& p) const noexcept;
};

// Least-squares rigid transform taking est positions onto ref positions (sizes must
// match; throws std::invalid_argument otherwise or when empty). With one pair, or all
// est positions equal, the rotation is undetermined and taken as 0.
Rigid2 align_rigid_2d(std::span<const StampedPose> est, std::span<const StampedPose> ref);

struct AteResult {
  std::size_t pairs = 0;
  Rigid2 alignment;               // applied to est
  double rmse = 0.0;              // m, position error after alignment
  double mean = 0.0;              // m
  double median = 0.0;            // m
  double max = 0.0;               // m
  double heading_rmse_deg = 0.0;  // heading error after alignment, wrapped
  double heading_max_deg = 0.0;
  double unaligned_rmse = 0.0;  // m, position error without any alignment
};

// Throws std::invalid_argument when the sizes differ or there are no pairs.
AteResult compute_ate(std::span<const StampedPose> est, std::span<const StampedPose> ref);

struct RpeResult {
  std::size_t k = 1;
  std::size_t pairs = 0;    // number of (i, i+k) relations; 0 when k >= size (stats then 0)
  double trans_mean = 0.0;  // m
  double trans_rmse = 0.0;  // m
  double trans_max = 0.0;   // m
  double rot_mean_deg = 0.0;
  double rot_rmse_deg = 0.0;
  double rot_max_deg = 0.0;
};

// Throws std::invalid_argument when the sizes differ or k is 0.
RpeResult compute_rpe(std::span<const StampedPose> est, std::span<const StampedPose> ref,
                      std::size_t k);

}  // namespace sensornet::eval

#pragma once
// The covariance of a point-to-line match in the shape of its normal equations J^T W J
// (IcpResult::normal_matrix), scaled to a model of one residual's variance: a corridor
// constrains a pose across its axis and barely along it. The scale is the model's, not the
// residuals' scatter (IcpResult::covariance), which is too confident: neighbouring returns on
// one wall err together (Censi, "An accurate closed-form estimate of ICP's covariance", ICRA
// 2007, for the shape). robot_node's back end
// weighs its loop closures with it, fusion_server's joint graph its sensor edges.

#include <array>
#include <cmath>
#include <optional>

namespace sensornet::registration {

struct MatchCovarianceModel {
  // Variance (m^2) of one residual, counting only the share of points that err
  // independently: e.g. (resolution^2 / 12) x points per independent one.
  double point_variance = 0.0;
  // A direction the points leave (nearly) free gets at most this variance: its mix of
  // metres and radians, max_translation_variance per unit of translation and
  // max_rotation_variance per unit of rotation.
  double max_translation_variance = 36.0;
  double max_rotation_variance = M_PI * M_PI;
  // Added to the diagonal: the model's floor (a match of a few hundred points is not
  // better than this, whatever the normal equations say).
  double floor_translation_variance = 0.0;
  double floor_rotation_variance = 0.0;
};

// Row-major (x, y, theta). Nothing when the normal matrix is not finite or has no positive
// trace (no correspondences).
std::optional<std::array<double, 9>> shaped_covariance(const std::array<double, 9>& normal_matrix,
                                                       const MatchCovarianceModel& model);

}  // namespace sensornet::registration

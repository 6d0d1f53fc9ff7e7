#pragma once
// The edge error of Konolige et al. (IROS 2010, eq. 2) and its Jacobians, whitened by the
// edge's sqrt-information, as a Ceres cost over two (x, y, theta) parameter blocks. Analytic
// rather than autodiff: the graph has one of these per edge and the terms are short.

#include <cmath>

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::pose_graph::detail {

// e = [R(a.theta)ᵀ (b.xy - a.xy) - z.xy; wrap(b.theta - a.theta - z.theta)]. The heading
// parameters are left unwrapped during the solve; only the error is wrapped.
inline Eigen::Vector3d edge_error(const double* a, const double* b, const Pose2D& z) {
  const double c = std::cos(a[2]);
  const double s = std::sin(a[2]);
  const double dx = b[0] - a[0];
  const double dy = b[1] - a[1];
  return {c * dx + s * dy - z.x, -s * dx + c * dy - z.y,
          geometry::wrap_angle(b[2] - a[2] - z.theta)};
}

class EdgeCost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  explicit EdgeCost(const Edge& edge)
      : measured_(edge.measured), sqrt_info_(edge.sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* a = parameters[0];
    const double* b = parameters[1];
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = sqrt_info_ * edge_error(a, b, measured_);
    if (jacobians == nullptr) return true;
    const double c = std::cos(a[2]);
    const double s = std::sin(a[2]);
    const double dx = b[0] - a[0];
    const double dy = b[1] - a[1];
    using RowMajor = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    if (jacobians[0] != nullptr) {
      RowMajor de_da;
      de_da << -c, -s, -s * dx + c * dy,  //
          s, -c, -c * dx - s * dy,        //
          0.0, 0.0, -1.0;
      Eigen::Map<RowMajor> j(jacobians[0]);
      j = sqrt_info_ * de_da;
    }
    if (jacobians[1] != nullptr) {
      RowMajor de_db;
      de_db << c, s, 0.0,  //
          -s, c, 0.0,      //
          0.0, 0.0, 1.0;
      Eigen::Map<RowMajor> j(jacobians[1]);
      j = sqrt_info_ * de_db;
    }
    return true;
  }

 private:
  Pose2D measured_;
  Eigen::Matrix3d sqrt_info_;
};

}  // namespace sensornet::pose_graph::detail

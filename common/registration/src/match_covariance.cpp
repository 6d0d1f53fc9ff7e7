#include "sensornet/registration/match_covariance.hpp"

#include <algorithm>

#include <Eigen/Eigenvalues>

namespace sensornet::registration {

std::optional<std::array<double, 9>> shaped_covariance(const std::array<double, 9>& normal_matrix,
                                                       const MatchCovarianceModel& model) {
  Eigen::Matrix3d h;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) h(i, j) = normal_matrix[static_cast<std::size_t>(3 * i + j)];
  }
  if (!h.allFinite() || h.trace() <= 0.0) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (h + h.transpose()));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d u = es.eigenvectors().col(k);
    const double cap = model.max_translation_variance * (u(0) * u(0) + u(1) * u(1)) +
                       model.max_rotation_variance * u(2) * u(2);
    const double ev = es.eigenvalues()(k);
    const double var = ev > 0.0 ? std::min(cap, model.point_variance / ev) : cap;
    cov += var * u * u.transpose();
  }
  cov(0, 0) += model.floor_translation_variance;
  cov(1, 1) += model.floor_translation_variance;
  cov(2, 2) += model.floor_rotation_variance;
  std::array<double, 9> out{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[static_cast<std::size_t>(3 * i + j)] = cov(i, j);
  }
  return out;
}

}  // namespace sensornet::registration

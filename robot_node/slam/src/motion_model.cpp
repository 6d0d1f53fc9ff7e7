#include "sensornet/slam/motion_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::slam {

void MotionNoise::validate() const {
  for (const auto& [name, v] : {std::pair{"alpha1", alpha1}, std::pair{"alpha2", alpha2},
                                std::pair{"alpha3", alpha3}, std::pair{"alpha4", alpha4}}) {
    if (!(v >= 0.0 && v < 10.0)) {
      throw std::invalid_argument(std::string("slam.motion.") + name +
                                  " must be in [0, 10): " + std::to_string(v));
    }
  }
}

OdometryDelta decompose(const Pose2D& from, const Pose2D& to) {
  return geometry::decompose(from, to, kMinTranslation);
}

MotionModel::MotionModel(const MotionNoise& noise) : noise_(noise) { noise_.validate(); }

Pose2D MotionModel::predict(const Pose2D& pose, const OdometryDelta& d) {
  return geometry::compose(pose, d);
}

Pose2D MotionModel::sample(const Pose2D& pose, const OdometryDelta& d, std::mt19937_64& rng) const {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double r1 = d.rot1 * d.rot1;
  const double r2 = d.rot2 * d.rot2;
  const double t2 = d.trans * d.trans;
  OdometryDelta noisy;
  noisy.rot1 = d.rot1 + std::sqrt(noise_.alpha1 * r1 + noise_.alpha2 * t2) * n01(rng);
  noisy.trans = d.trans + std::sqrt(noise_.alpha3 * t2 + noise_.alpha4 * (r1 + r2)) * n01(rng);
  noisy.rot2 = d.rot2 + std::sqrt(noise_.alpha1 * r2 + noise_.alpha2 * t2) * n01(rng);
  return predict(pose, noisy);
}

void MotionModel::spread(const OdometryDelta& d, double& sigma_xy, double& sigma_theta) const {
  const double rot = std::fabs(d.rot1) + std::fabs(d.rot2);
  // Floors: even a standing robot's pose is known to a few millimetres only.
  sigma_xy = std::sqrt(noise_.alpha3 * d.trans * d.trans + noise_.alpha4 * rot * rot) + 0.005;
  sigma_theta = std::sqrt(noise_.alpha1 * rot * rot + noise_.alpha2 * d.trans * d.trans) + 0.002;
}

}  // namespace sensornet::slam

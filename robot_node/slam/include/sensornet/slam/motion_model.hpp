#pragma once
// The odometry motion model of Thrun, Burgard & Fox, "Probabilistic Robotics",
// 5.4: a motion is a rotation, a translation and a rotation, each perturbed by noise
// whose variance grows with the motion (alpha1..alpha4). The split itself is
// geometry::decompose / geometry::compose.

#include <random>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/messages/common.hpp"

namespace sensornet::slam {

struct MotionNoise {
  double alpha1 = 0.05;  // rotation noise from rotation (rad^2 / rad^2)
  double alpha2 = 0.01;  // rotation noise from translation (rad^2 / m^2)
  double alpha3 = 0.05;  // translation noise from translation (m^2 / m^2)
  double alpha4 = 0.01;  // translation noise from rotation (m^2 / rad^2)
  void validate() const;
};

using geometry::OdometryDelta;

// Below this translation (m) the direction of travel is noise: rot1 = 0, all turn in rot2.
inline constexpr double kMinTranslation = 1e-3;

// geometry::decompose(from, to, kMinTranslation), angles wrapped.
OdometryDelta decompose(const Pose2D& from, const Pose2D& to);

class MotionModel {
 public:
  explicit MotionModel(const MotionNoise& noise);
  // The pose after the odometry motion from->to, applied to `pose` without noise.
  static Pose2D predict(const Pose2D& pose, const OdometryDelta& d);
  // A sample of the pose after the motion, with noise.
  Pose2D sample(const Pose2D& pose, const OdometryDelta& d, std::mt19937_64& rng) const;
  // Standard deviations (x/y in m, heading in rad) of a Gaussian around predict():
  // used to weigh scan-matcher candidates by how plausible odometry finds them.
  void spread(const OdometryDelta& d, double& sigma_xy, double& sigma_theta) const;

 private:
  MotionNoise noise_;
};

}  // namespace sensornet::slam

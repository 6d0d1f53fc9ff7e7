#pragma once
// SE(2) arithmetic on Pose2D: composition (the ⊕ of Smith, Self & Cheeseman 1990),
// inverse, relative pose, angle wrapping. Header-only: used on every hot path.

#include <cmath>

#include "sensornet/messages/common.hpp"

namespace sensornet::geometry {

// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// a ⊕ b: the pose b, given in a's frame, expressed in a's parent frame.
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.theta + b.theta)};
}

// ⊖a: the parent frame's origin seen from a.
inline Pose2D inverse(const Pose2D& a) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, wrap_angle(-a.theta)};
}

// ⊖a ⊕ b: b seen from a.
inline Pose2D between(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(b.theta - a.theta)};
}

inline Point2D transform(const Pose2D& a, const Point2D& p) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  return {a.x + c * p.x - s * p.y, a.y + s * p.x + c * p.y};
}

// Linear interpolation of position, shortest-arc interpolation of heading.
inline Pose2D interpolate(const Pose2D& a, const Pose2D& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
          wrap_angle(a.theta + t * wrap_angle(b.theta - a.theta))};
}

}  // namespace sensornet::geometry

#pragma once
// SE(2) arithmetic on Pose2D: composition (the ⊕ of Smith, Self & Cheeseman 1990),
// inverse, relative pose, angle wrapping, and the odometry motion model's split of a
// motion into (rot1, trans, rot2). Header-only: used on every hot path.

#include <cmath>

#include "sensornet/messages/common.hpp"

namespace sensornet::geometry {

// Wraps an angle to (-pi, pi]. Always reduces: an angle already in range may come back
// rounded (by an ulp or so).
inline double wrap_angle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// Wraps an angle to (-pi, pi] like wrap_angle, but an angle already in range is returned
// unchanged, bit for bit.
inline double normalize_angle(double a) {
  if (a > -M_PI && a <= M_PI) return a;
  return wrap_angle(a);
}

// How an operation brings the headings it computes into (-pi, pi].
enum class AngleReduction {
  kWrap,       // wrap_angle
  kNormalize,  // normalize_angle (in-range angles untouched)
};

inline double reduce_angle(double a, AngleReduction r) {
  return r == AngleReduction::kWrap ? wrap_angle(a) : normalize_angle(a);
}

// a ⊕ b: the pose b, given in a's frame, expressed in a's parent frame.
inline Pose2D compose(const Pose2D& a, const Pose2D& b, AngleReduction r = AngleReduction::kWrap) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, reduce_angle(a.theta + b.theta, r)};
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

// p rotated by theta about the origin.
inline Point2D rotate(double theta, const Point2D& p) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {c * p.x - s * p.y, s * p.x + c * p.y};
}

inline Point2D transform(const Pose2D& a, const Point2D& p) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  return {a.x + c * p.x - s * p.y, a.y + s * p.x + c * p.y};
}

// transform(a, .) with a's rotation evaluated once, for many points: the same values, without
// a sine and cosine per point (a tenth of robot_node's scan work before).
class PointTransform {
 public:
  explicit PointTransform(const Pose2D& a)
      : x_(a.x), y_(a.y), c_(std::cos(a.theta)), s_(std::sin(a.theta)) {}
  Point2D operator()(const Point2D& p) const {
    return {x_ + c_ * p.x - s_ * p.y, y_ + s_ * p.x + c_ * p.y};
  }

 private:
  double x_, y_, c_, s_;
};

// Linear interpolation of position, shortest-arc interpolation of heading.
inline Pose2D interpolate(const Pose2D& a, const Pose2D& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
          wrap_angle(a.theta + t * wrap_angle(b.theta - a.theta))};
}

// A motion as the odometry motion model sees it (Thrun, Burgard & Fox, "Probabilistic
// Robotics", 5.4): turn by rot1 towards the direction of travel, go trans metres straight,
// turn by rot2 to the final heading.
struct OdometryDelta {
  double rot1 = 0.0;   // rad
  double trans = 0.0;  // m, >= 0
  double rot2 = 0.0;   // rad
};

// The motion from a to b (both in the same frame). Below `min_translation` metres the
// direction of travel is meaningless: rot1 = 0 and the whole turn goes into rot2 (pass
// the smallest positive double to get rot1 = 0 only for no translation at all).
//   kWrap:      rot2 = wrap(b.theta - a.theta - rot1)
//   kNormalize: rot2 = normalize(normalize(b.theta - a.theta) - rot1)
inline OdometryDelta decompose(const Pose2D& a, const Pose2D& b, double min_translation,
                               AngleReduction r = AngleReduction::kWrap) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  OdometryDelta d;
  d.trans = std::hypot(dx, dy);
  d.rot1 = d.trans < min_translation ? 0.0 : reduce_angle(std::atan2(dy, dx) - a.theta, r);
  if (r == AngleReduction::kWrap) {
    d.rot2 = wrap_angle(b.theta - a.theta - d.rot1);
  } else {
    d.rot2 = normalize_angle(normalize_angle(b.theta - a.theta) - d.rot1);
  }
  return d;
}

// The pose after the motion d from `pose`: the inverse of decompose() (up to rounding).
inline Pose2D compose(const Pose2D& pose, const OdometryDelta& d,
                      AngleReduction r = AngleReduction::kWrap) {
  const double heading = pose.theta + d.rot1;
  return {pose.x + d.trans * std::cos(heading), pose.y + d.trans * std::sin(heading),
          reduce_angle(heading + d.rot2, r)};
}

}  // namespace sensornet::geometry

#include "sensornet/validation/odometry_gate.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::validation {

double OdometryGate::share(const Sample& from, double t, const Pose2D& to) const {
  const double dt = t - from.t;
  const double travel = std::hypot(to.x - from.pose.x, to.y - from.pose.y);
  const double turn = std::abs(geometry::normalize_angle(to.theta - from.pose.theta));
  // The stamps are arrival times: two samples stamped 0.1 ms apart may be a period apart.
  const double span = dt + bounds_.odometry_stamp_jitter;
  const double by_travel = travel / (bounds_.max_speed * span);
  const double by_turn = turn / (bounds_.max_turn_rate * span);
  // NaN stays NaN (never <= 1): std::max would drop it when it comes second.
  if (std::isnan(by_travel) || std::isnan(by_turn)) return std::nan("");
  return std::max(by_travel, by_turn);
}

Pose2D OdometryGate::anchored(const Pose2D& raw) const {
  return offset_ ? geometry::compose(*offset_, raw) : raw;
}

OdometryGate::Verdict OdometryGate::admit(double t, const Pose2D& raw) {
  Verdict v;
  if (!last_ || !(t > last_->t)) {
    if (!last_) last_ = Sample{t, raw};
    v.pose = anchored(raw);
    return v;
  }
  if (const double s = share(*last_, t, raw); s <= 1.0) {
    worst_step_ = std::max(worst_step_, s);
    last_ = Sample{t, raw};
    jump_.reset();
    jump_to_.reset();
    v.pose = anchored(raw);
    return v;
  }
  // A run of rejected samples that agree with each other may be a reset in the making.
  if (!jump_ || !(share(*jump_to_, t, raw) <= 1.0)) jump_ = Sample{t, raw};
  jump_to_ = Sample{t, raw};
  if (t - jump_->t >= bounds_.odometry_reset_after) {
    // The raw pose maps onto the last good (anchored) one: no motion across the reset.
    const Pose2D good = anchored(last_->pose);
    offset_ = geometry::compose(good, geometry::inverse(raw));
    last_ = Sample{t, raw};
    jump_.reset();
    jump_to_.reset();
    ++resets_;
    v.pose = anchored(raw);
    v.reset = true;
    return v;
  }
  const double dt = t - last_->t;
  v.rejection = Rejection{
      "odometry.step",
      fmt::format("({:.3f}, {:.3f}, {:.3f}) is {:.3f} m and {:.3f} rad from the last good sample "
                  "{:.3f} s before (at most {:.3f} m/s, {:.3f} rad/s)",
                  raw.x, raw.y, raw.theta, std::hypot(raw.x - last_->pose.x, raw.y - last_->pose.y),
                  std::abs(geometry::normalize_angle(raw.theta - last_->pose.theta)), dt,
                  bounds_.max_speed, bounds_.max_turn_rate)};
  return v;
}

}  // namespace sensornet::validation

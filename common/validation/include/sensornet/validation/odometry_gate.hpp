#pragma once
// Whether an odometry sample is a motion a robot can make since the last one it accepted:
// at most max_speed * (dt + odometry_stamp_jitter) of travel and max_turn_rate * (dt +
// odometry_stamp_jitter) of turn (InputBounds; stamps are arrival times, so dt alone may be
// a fraction of the time the robot had). A sample that is not (a glitch, a wrap of the encoder
// counts, a driver that jumps) is rejected and the last good one stays the reference, so a burst of
// glitches never moves the robot.
//
// A jump that persists is a reset (a driver restarted, odometry zeroed): when the samples
// after it agree with each other for odometry_reset_after seconds, the gate takes them and
// re-anchors them on the last good pose (what it returns is then the raw pose moved by that
// offset), so the path goes on without the jump and the scan matcher corrects what moved in
// between. Until the first reset the raw poses pass untouched, bit for bit.

#include <optional>

#include "sensornet/messages/common.hpp"
#include "sensornet/validation/input_bounds.hpp"
#include "sensornet/validation/message_checks.hpp"

namespace sensornet::validation {

class OdometryGate {
 public:
  explicit OdometryGate(const InputBounds& bounds) : bounds_(bounds) {}

  struct Verdict {
    std::optional<Rejection> rejection;  // set: drop the sample
    Pose2D pose;                         // else: the pose to use (re-anchored after a reset)
    bool reset = false;                  // this sample re-anchored the odometry
  };
  // `t`: the sample's stamp (s); `raw`: a finite pose (check_odometry first). A sample not
  // newer than the last accepted one is passed on unjudged (the odometry buffer counts
  // samples out of order).
  Verdict admit(double t, const Pose2D& raw);

  uint64_t resets() const { return resets_; }
  // The largest share of the bound an accepted step used (travel / (max_speed * span) or
  // turn / (max_turn_rate * span), whichever is larger): how close a log came to the gate.
  double worst_step() const { return worst_step_; }

 private:
  struct Sample {
    double t;
    Pose2D pose;
  };
  // The step's share of the bound: <= 1 is a motion a robot can make.
  double share(const Sample& from, double t, const Pose2D& to) const;
  Pose2D anchored(const Pose2D& raw) const;

  InputBounds bounds_;
  std::optional<Sample> last_;     // the last accepted sample (raw)
  std::optional<Sample> jump_;     // the first sample of a run of rejected, self-consistent ones
  std::optional<Sample> jump_to_;  // its newest
  std::optional<Pose2D> offset_;   // raw -> anchored, after a reset
  uint64_t resets_ = 0;
  double worst_step_ = 0.0;
};

}  // namespace sensornet::validation

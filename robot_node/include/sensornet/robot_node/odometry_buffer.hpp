#pragma once
// Recent odometry, interpolated at any time it covers: gives the odometry pose at a
// scan's time, and at each beam's time for motion-distortion correction.

#include <deque>
#include <optional>

#include "sensornet/messages/common.hpp"

namespace sensornet::robot_node {

class OdometryBuffer {
 public:
  explicit OdometryBuffer(double keep_seconds = 10.0) : keep_(keep_seconds) {}

  // Samples must come in time order; an older one is dropped (and counted), and so is one
  // whose stamp or pose is not finite, or beyond 1000 km (or 1e6 rad).
  void add(double t, const Pose2D& pose);
  // The pose at t, interpolated; nothing when t is outside the samples held.
  std::optional<Pose2D> at(double t) const;
  std::optional<double> newest() const;
  uint64_t dropped() const { return dropped_; }

 private:
  struct Sample {
    double t;
    Pose2D pose;
  };
  double keep_;
  std::deque<Sample> samples_;
  uint64_t dropped_ = 0;
};

}  // namespace sensornet::robot_node

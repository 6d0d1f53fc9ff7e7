#pragma once
// A moving obstacle: a circle (a person, radius ~0.2 m) walking a polyline at constant
// speed. Its position is a pure function of time.

#include <optional>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet::sim {

struct Walker {
  enum class Mode {
    kBackAndForth,  // path[0] -> path[n-1] -> path[0] -> ...
    kLoop,          // path[0] -> ... -> path[n-1] -> path[0] (closing segment) -> ...
  };
  std::vector<Point2D> path;  // at least one point (one point: standing still)
  double speed = 1.0;         // m/s, >= 0
  double radius = 0.2;        // m, > 0
  Mode mode = Mode::kBackAndForth;
  double start_time = 0.0;  // s: the walker is at path[0] at this time (and moving on);
                            // earlier times extrapolate the motion backwards

  // Throws std::invalid_argument naming the field.
  void validate() const;
  // Position at time t (seconds, same clock as LaserScan stamps).
  Point2D position_at(double t) const;
  // Distance along the ray (origin, unit direction) to the circle at time t; nullopt when
  // the ray misses it. 0 when the origin is inside the circle.
  std::optional<double> intersect(const Point2D& origin, const Point2D& direction, double t) const;
};

}  // namespace sensornet::sim

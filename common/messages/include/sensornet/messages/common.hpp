#pragma once
// Plain application types mirroring idl/Common.idl. Algorithm code and the DDS
// layer's users see only these; the generated wire types stay inside the backends.

#include <array>
#include <cstdint>
#include <string>

namespace sensornet {

struct Time {
  int32_t sec = 0;
  uint32_t nanosec = 0;

  static Time from_nanoseconds(int64_t ns);
  static Time from_seconds(double s);
  static Time now();  // the system (wall) clock
  int64_t nanoseconds() const { return int64_t{sec} * 1'000'000'000 + nanosec; }
  double seconds() const { return sec + nanosec * 1e-9; }
  bool operator==(const Time&) const = default;
  auto operator<=>(const Time&) const = default;
};

struct Header {
  Time stamp;
  std::string frame_id;
  bool operator==(const Header&) const = default;
};

struct Point2D {
  double x = 0.0;
  double y = 0.0;
  bool operator==(const Point2D&) const = default;
};

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  bool operator==(const Pose2D&) const = default;
};

// covariance is row-major over (x, y, theta).
struct Pose2DWithCovariance {
  Pose2D pose;
  std::array<double, 9> covariance{};
  bool operator==(const Pose2DWithCovariance&) const = default;
};

struct Twist2D {
  double vx = 0.0;
  double vy = 0.0;
  double omega = 0.0;
  bool operator==(const Twist2D&) const = default;
};

struct TimedPose2D {
  Time stamp;
  Pose2D pose;
  bool operator==(const TimedPose2D&) const = default;
};

}  // namespace sensornet

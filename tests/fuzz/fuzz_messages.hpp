#pragma once
// Well-formed messages with arbitrary contents from the fuzz bytes, for the node cores' input
// paths (fusion_driver_fuzz.cpp, robot_core_fuzz.cpp): every field any value its type holds,
// numbers often NaN, infinite or huge (Bytes::number), but sizes bounded so one input runs
// fast: grids of at most 200 x 200 cells, scans of at most 1081 beams.

#include <spdlog/spdlog.h>

#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "sensornet/messages/messages.hpp"

namespace sensornet::fuzz {

// The cores log every rejected input: the lines would cost more than the inputs.
inline void quiet_logs() {
  static const bool quiet = [] {
    spdlog::set_level(spdlog::level::off);
    return true;
  }();
  (void)quiet;
}

inline constexpr uint32_t kMaxGridSide = 200;
inline constexpr std::size_t kMaxBeams = 1081;

// One of `ids`, or now and then a made-up one.
inline std::string pick_id(Bytes& in, const std::vector<std::string>& ids) {
  const uint8_t k = in.byte();
  if (k < 240 && !ids.empty()) return ids[k % ids.size()];
  return in.text(8);
}

// Mostly near `t` (s), sometimes any stamp at all (nanosec beyond a second included).
inline Time stamp_near(Bytes& in, double t) {
  if (in.byte() < 16) return Time{in.integral<int32_t>(), in.integral<uint32_t>()};
  const double dt = static_cast<double>(in.integral<int16_t>()) / 1000.0;  // +-32 s
  return Time::from_seconds(t + dt);
}

inline Pose2D pose(Bytes& in, double extent) {
  return {in.number(-extent, extent), in.number(-extent, extent), in.number(-4.0, 4.0)};
}

inline Pose2DWithCovariance pose_with_covariance(Bytes& in, double extent) {
  Pose2DWithCovariance p;
  p.pose = pose(in, extent);
  if (in.boolean())
    for (double& c : p.covariance) c = in.number(0.0, 0.1);
  return p;
}

// A grid of walls: a fill value, then up to 8 straight runs of one value each; now and then
// a data size that does not match width x height.
inline OccupancyGrid grid(Bytes& in, const std::string& map_id, double t) {
  OccupancyGrid g;
  g.header.stamp = stamp_near(in, t);
  g.header.frame_id = in.boolean() ? "map" : in.text(4);
  g.map_id = map_id;
  g.resolution = in.number(0.02, 0.2);
  g.width = in.in_range<uint32_t>(0, kMaxGridSide);
  g.height = in.in_range<uint32_t>(0, kMaxGridSide);
  g.origin = pose(in, 20.0);
  const auto fill_kind = in.byte();
  const int8_t fill = fill_kind < 100   ? OccupancyGrid::kUnknown
                      : fill_kind < 200 ? OccupancyGrid::kFree
                                        : static_cast<int8_t>(in.byte());
  std::size_t cells = std::size_t{g.width} * g.height;
  if (in.byte() < 8) cells = in.in_range<std::size_t>(0, std::size_t{kMaxGridSide} * kMaxGridSide);
  g.data.assign(cells, fill);
  const int runs = in.in_range(0, 8);
  for (int r = 0; r < runs && g.width > 0 && g.height > 0; ++r) {
    const uint32_t x = in.in_range<uint32_t>(0, g.width - 1);
    const uint32_t y = in.in_range<uint32_t>(0, g.height - 1);
    const uint32_t len = in.in_range<uint32_t>(1, kMaxGridSide);
    const bool horizontal = in.boolean();
    const uint8_t v = in.byte();
    const int8_t value = v < 200 ? OccupancyGrid::kOccupied : static_cast<int8_t>(v);
    for (uint32_t k = 0; k < len; ++k) {
      const uint32_t cx = horizontal ? x + k : x;
      const uint32_t cy = horizontal ? y : y + k;
      if (cx >= g.width || cy >= g.height) break;
      const std::size_t i = std::size_t{cy} * g.width + cx;
      if (i < g.data.size()) g.data[i] = value;
    }
  }
  return g;
}

// A sweep: beams mostly at walls a few metres away, any of them NaN, infinite, negative.
inline LaserScan scan(Bytes& in, const std::string& sensor_id, double t) {
  LaserScan s;
  s.header.stamp = stamp_near(in, t);
  s.header.frame_id = "laser";
  s.sensor_id = sensor_id;
  s.angle_min = in.number_f(-3.2F, 0.0F);
  s.angle_increment = in.number_f(0.0F, 0.02F);
  s.time_increment = in.number_f(0.0F, 1e-4F);
  s.scan_time = in.number_f(0.0F, 0.2F);
  s.range_min = in.number_f(0.0F, 0.2F);
  s.range_max = in.number_f(4.0F, 30.0F);
  const std::size_t n =
      in.byte() < 200 ? in.in_range<std::size_t>(0, 400) : in.in_range<std::size_t>(0, kMaxBeams);
  const float base = in.number_f(0.5F, 8.0F);
  const uint8_t wobble = in.byte();
  s.ranges.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.ranges[i] = base + 0.01F * static_cast<float>((i * wobble) % 97);
  }
  const int odd = in.in_range(0, 16);  // beams of any value
  for (int k = 0; k < odd && n > 0; ++k)
    s.ranges[in.in_range<std::size_t>(0, n - 1)] = in.number_f(0, 40);
  if (in.boolean()) s.intensities.assign(in.boolean() ? n : in.in_range<std::size_t>(0, 8), 1.0F);
  return s;
}

inline Odometry odometry(Bytes& in, const std::string& robot_id, double t, const Pose2D& at) {
  Odometry o;
  o.header.stamp = stamp_near(in, t);
  o.header.frame_id = "odom";
  o.robot_id = robot_id;
  o.pose = pose_with_covariance(in, 1.0);
  if (in.byte() < 224) {  // mostly a small step from the last pose: the robot drives
    o.pose.pose.x = at.x + (o.pose.pose.x == o.pose.pose.x ? o.pose.pose.x * 0.1 : 0.0);
    o.pose.pose.y = at.y + (o.pose.pose.y == o.pose.pose.y ? o.pose.pose.y * 0.1 : 0.0);
  }
  o.twist = {in.number(-1, 1), in.number(-1, 1), in.number(-1, 1)};
  return o;
}

inline MotionEvent motion(Bytes& in, const std::string& sensor_id, double t) {
  MotionEvent m;
  m.header.stamp = stamp_near(in, t);
  m.sensor_id = sensor_id;
  m.point_count = in.integral<uint32_t>();
  m.region_min = {in.number(-20, 20), in.number(-20, 20)};
  m.region_max = {in.number(-20, 20), in.number(-20, 20)};
  m.centroid = {in.number(-20, 20), in.number(-20, 20)};
  m.points.resize(in.in_range<std::size_t>(0, 64));
  for (Point2D& p : m.points) p = {in.number(-20, 20), in.number(-20, 20)};
  return m;
}

inline NodeStatus status(Bytes& in, const std::string& node_id, double t) {
  NodeStatus s;
  s.header.stamp = stamp_near(in, t);
  s.node_id = node_id;
  s.role = in.boolean() ? "sensor" : in.text(8);
  s.version = "0.1.0";
  s.vendor = in.boolean() ? "fastdds" : in.text(8);
  s.uptime_s = in.number(0, 1e4);
  s.health = static_cast<HealthLevel>(in.in_range(0, 2));
  s.counters.resize(in.in_range<std::size_t>(0, 8));
  for (Counter& c : s.counters)
    c = {in.text(12, "abcdefghijklmnopqrstuvwxyz_"), in.integral<uint64_t>()};
  s.last_error = in.text(32);
  return s;
}

inline SensorPoseEstimate estimate(Bytes& in, const std::string& sensor_id, double t) {
  SensorPoseEstimate e;
  e.header.stamp = stamp_near(in, t);
  e.sensor_id = sensor_id;
  e.pose = pose_with_covariance(in, 20.0);
  e.fit_score = in.number(0, 1);
  e.overlap = in.number(0, 1);
  e.state = static_cast<RegistrationState>(in.in_range(0, 3));
  e.reason = in.text(16);
  return e;
}

}  // namespace sensornet::fuzz

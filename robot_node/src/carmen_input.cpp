#include "sensornet/robot_node/carmen_input.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::robot_node {
namespace {

// Two mounting estimates are the same offset within these (the FLASER fields are
// printed with 6 decimals: 1e-6 m, 1e-6 rad).
constexpr double kSameOffset = 1e-3;     // m
constexpr double kSameAngle = 1e-3;      // rad
constexpr double kMaxMountOffset = 1.0;  // m: a laser sits on the robot

bool is_zero(const Pose2D& p) { return p.x == 0.0 && p.y == 0.0 && p.theta == 0.0; }

std::optional<double> param_number(const logs::ScanLog& log, std::string_view name) {
  std::optional<double> value;
  for (const auto& p : log.params) {
    if (p.name != name) continue;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(p.value.data(), p.value.data() + p.value.size(), v);
    if (ec == std::errc{} && ptr == p.value.data() + p.value.size() && std::isfinite(v)) value = v;
  }
  return value;  // the last setting wins, as in CARMEN's param server
}

std::optional<Pose2D> mounting_from_params(const logs::ScanLog& log) {
  const auto forward = param_number(log, "robot_frontlaser_offset");
  if (!forward) return std::nullopt;
  return Pose2D{*forward, param_number(log, "robot_frontlaser_side_offset").value_or(0.0),
                param_number(log, "robot_frontlaser_angular_offset").value_or(0.0)};
}

std::optional<Pose2D> mounting_from_poses(const logs::ScanLog& log) {
  if (log.scans.empty()) return std::nullopt;
  const Pose2D first = geometry::between(log.scans.front().odom_pose, log.scans.front().pose);
  if (std::hypot(first.x, first.y) > kMaxMountOffset) return std::nullopt;
  for (const auto& s : log.scans) {
    const Pose2D m = geometry::between(s.odom_pose, s.pose);
    if (std::hypot(m.x - first.x, m.y - first.y) > kSameOffset ||
        std::fabs(geometry::wrap_angle(m.theta - first.theta)) > kSameAngle)
      return std::nullopt;
  }
  return first;
}

// ODOM poses usable for interpolation: strictly increasing, finite timestamps.
bool odometry_usable(const std::vector<logs::OdomRecord>& odom) {
  if (odom.size() < 2) return false;
  for (std::size_t i = 1; i < odom.size(); ++i) {
    if (!(odom[i].timestamp > odom[i - 1].timestamp)) return false;
  }
  return true;
}

}  // namespace

CarmenInput prepare_carmen_input(const logs::ScanLog& log, const Pose2D& configured) {
  CarmenInput in;
  if (!is_zero(configured)) {
    in.mounting = configured;
    in.mounting_source = "config";
  } else if (const auto p = mounting_from_params(log)) {
    in.mounting = *p;
    in.mounting_source = "PARAM";
  } else if (const auto f = mounting_from_poses(log)) {
    in.mounting = *f;
    in.mounting_source = "FLASER poses";
  } else {
    in.mounting_source = "none";
  }
  const bool interpolate = odometry_usable(log.odometry);
  in.odometry.reserve(log.scans.size());
  const auto& odom = log.odometry;
  for (const auto& s : log.scans) {
    if (interpolate && s.timestamp >= odom.front().timestamp &&
        s.timestamp <= odom.back().timestamp) {
      const auto it =
          std::lower_bound(odom.begin(), odom.end(), s.timestamp,
                           [](const logs::OdomRecord& o, double t) { return o.timestamp < t; });
      const auto& b = *it;
      const auto& a = it == odom.begin() ? *it : *(it - 1);
      const double span = b.timestamp - a.timestamp;
      const double f = span > 0.0 ? (s.timestamp - a.timestamp) / span : 0.0;
      in.odometry.push_back(geometry::interpolate(a.pose, b.pose, f));
      ++in.interpolated;
    } else {
      in.odometry.push_back(s.odom_pose);
      ++in.from_scan_line;
    }
  }
  return in;
}

}  // namespace sensornet::robot_node

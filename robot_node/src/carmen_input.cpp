#include "sensornet/robot_node/carmen_input.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/validation/odometry_gate.hpp"

namespace sensornet::robot_node {
namespace {

// Two mounting estimates are the same offset within these (the FLASER fields are
// printed with 6 decimals: 1e-6 m, 1e-6 rad).
constexpr double kSameOffset = 1e-3;     // m
constexpr double kSameAngle = 1e-3;      // rad
constexpr double kMaxMountOffset = 1.0;  // m: a laser sits on the robot

bool is_zero(const Pose2D& p) { return p.x == 0.0 && p.y == 0.0 && p.theta == 0.0; }

bool finite(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

void note_rejected(CarmenInput& in, uint64_t line) {
  if (in.first_rejected_line == 0) in.first_rejected_line = line;
}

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

// The ODOM poses with every step that contradicts its own velocity turned round (see the
// header), counting the steps.
std::vector<Pose2D> direction_checked(const std::vector<logs::OdomRecord>& odom, CarmenInput& in) {
  std::vector<bool> contradicted(odom.size(), false);
  for (std::size_t i = 1; i < odom.size(); ++i) {
    const double v = 0.5 * (odom[i - 1].tv + odom[i].tv);
    const double forward = geometry::between(odom[i - 1].pose, odom[i].pose).x;
    if (v * forward > 0.0) ++in.steps_agreeing;
    if (v * forward < 0.0) {
      ++in.steps_contradicted;
      contradicted[i] = true;
    }
  }
  std::vector<Pose2D> poses;
  poses.reserve(odom.size());
  for (const auto& o : odom) poses.push_back(o.pose);
  if (in.steps_contradicted == 0 || in.steps_contradicted >= in.steps_agreeing) return poses;
  for (std::size_t i = 1; i < odom.size(); ++i) {
    Pose2D step = geometry::between(odom[i - 1].pose, odom[i].pose);
    if (contradicted[i]) {
      step.x = -step.x;
      step.y = -step.y;
      ++in.steps_reversed;
    }
    poses[i] = geometry::compose(poses[i - 1], step);
  }
  return poses;
}

}  // namespace

CarmenInput prepare_carmen_input(const logs::ScanLog& log, const Pose2D& configured,
                                 const validation::InputBounds& bounds) {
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
  // A non-finite reading would turn every pose after it into NaN: ODOM lines with one are
  // left out of the interpolation; a scan line's own odometry with one is replaced by the
  // previous scan's (the robot taken to stand still; the scan matcher finds the motion).
  std::vector<logs::OdomRecord> odom;
  odom.reserve(log.odometry.size());
  for (const auto& o : log.odometry) {
    if (finite(o.pose) && std::isfinite(o.tv) && std::isfinite(o.timestamp)) {
      odom.push_back(o);
    } else {
      ++in.odometry_lines_rejected;
      note_rejected(in, o.line);
    }
  }
  // A finite pose no robot can reach from the last good one (validation::OdometryGate) is
  // left out the same way, or re-anchored when the jump persists (a reset). Only where the
  // stamps can time a step: ODOM lines out of order are not interpolated anyway.
  if (odometry_usable(odom)) {
    validation::OdometryGate gate(bounds);
    std::vector<logs::OdomRecord> kept;
    kept.reserve(odom.size());
    for (const auto& o : odom) {
      const validation::OdometryGate::Verdict v = gate.admit(o.timestamp, o.pose);
      if (v.rejection) {
        ++in.odometry_steps_rejected;
        note_rejected(in, o.line);
        continue;
      }
      kept.push_back(o);
      kept.back().pose = v.pose;
    }
    odom = std::move(kept);
    in.odometry_resets = gate.resets();
    in.odometry_worst_step = gate.worst_step();
  }
  const bool interpolate = odometry_usable(odom);
  in.odometry.reserve(log.scans.size());
  const std::vector<Pose2D> poses =
      interpolate ? direction_checked(odom, in) : std::vector<Pose2D>{};
  Pose2D last_line_odometry;  // the latest good scan-line odometry
  validation::OdometryGate line_gate(bounds);
  for (const auto& s : log.scans) {
    Pose2D line_odometry = s.odom_pose;
    if (!finite(line_odometry)) {
      line_odometry = last_line_odometry;
      ++in.scan_odometry_rejected;
      note_rejected(in, s.line);
    } else if (const auto v = line_gate.admit(s.timestamp, line_odometry); v.rejection) {
      line_odometry = last_line_odometry;
      ++in.odometry_steps_rejected;
      note_rejected(in, s.line);
    } else {
      line_odometry = v.pose;
      last_line_odometry = line_odometry;
    }
    if (interpolate && s.timestamp >= odom.front().timestamp &&
        s.timestamp <= odom.back().timestamp) {
      const auto it =
          std::lower_bound(odom.begin(), odom.end(), s.timestamp,
                           [](const logs::OdomRecord& o, double t) { return o.timestamp < t; });
      const std::size_t b = static_cast<std::size_t>(it - odom.begin());
      const std::size_t a = b == 0 ? 0 : b - 1;
      const double span = odom[b].timestamp - odom[a].timestamp;
      const double f = span > 0.0 ? (s.timestamp - odom[a].timestamp) / span : 0.0;
      in.odometry.push_back(geometry::interpolate(poses[a], poses[b], f));
      ++in.interpolated;
    } else if (in.steps_reversed > 0) {
      // Outside the ODOM span: the line's own odometry, carried on from the nearest ODOM
      // pose so that the turned-round chain has no seam.
      const std::size_t k = s.timestamp < odom.front().timestamp ? 0 : odom.size() - 1;
      in.odometry.push_back(
          geometry::compose(poses[k], geometry::between(odom[k].pose, line_odometry)));
      ++in.from_scan_line;
    } else {
      in.odometry.push_back(line_odometry);
      ++in.from_scan_line;
    }
  }
  in.odometry_resets += line_gate.resets();
  in.odometry_worst_step = std::max(in.odometry_worst_step, line_gate.worst_step());
  return in;
}

}  // namespace sensornet::robot_node

#include "sensornet/robot_sim/simulated_robot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace sensornet::robot_sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int64_t kNsPerS = 1'000'000'000;
// Below this translation an increment is a pure rotation for the noise model.
constexpr double kPureRotation = 1e-6;
// rot1 = 0 only for no translation at all (trans < the smallest positive double).
constexpr double kAnyTranslation = std::numeric_limits<double>::denorm_min();

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw std::invalid_argument("SimRobotOptions." + field + ": " + what);
}

bool finite(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Seconds to nanoseconds, rounded up (so a duration never makes the robot faster).
int64_t ceil_ns(double seconds) {
  return std::max<int64_t>(1, static_cast<int64_t>(std::ceil(seconds * 1e9)));
}

sim::SimulatedLidarOptions lidar_options(const SimRobotOptions& o) {
  sim::SimulatedLidarOptions l;
  l.sensor_id = o.sensor_id;
  l.frame_id = o.laser_frame_id;
  l.noise = o.lidar_noise;
  return l;
}

}  // namespace

void SimRobotOptions::validate() const {
  if (waypoints.empty() == trajectory.empty()) {
    fail("waypoints", "give exactly one of waypoints or trajectory");
  }
  if (!waypoints.empty()) {
    if (waypoints.size() < 2) fail("waypoints", "needs at least two points");
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      if (!std::isfinite(waypoints[i].x) || !std::isfinite(waypoints[i].y)) {
        fail("waypoints", "point " + std::to_string(i) + " is not finite");
      }
    }
    bool moves = false;
    for (std::size_t i = 1; i < waypoints.size(); ++i) {
      moves = moves || waypoints[i] != waypoints[0];
    }
    if (!moves) fail("waypoints", "all points are the same: the path has zero length");
  } else {
    if (trajectory.size() < 2) fail("trajectory", "needs at least two poses");
    for (std::size_t i = 0; i < trajectory.size(); ++i) {
      if (!finite(trajectory[i].pose)) {
        fail("trajectory", "pose " + std::to_string(i) + " is not finite");
      }
      if (i > 0 && trajectory[i].stamp <= trajectory[i - 1].stamp) {
        fail("trajectory", "stamps must increase strictly (pose " + std::to_string(i) + ")");
      }
    }
  }
  if (!std::isfinite(speed) || speed <= 0.0) fail("speed", "must be > 0");
  if (!std::isfinite(max_angular_rate) || max_angular_rate <= 0.0) {
    fail("max_angular_rate", "must be > 0");
  }
  if (initial_heading && !std::isfinite(*initial_heading))
    fail("initial_heading", "must be finite");
  try {
    lidar.validate();
  } catch (const std::invalid_argument& e) {
    fail("lidar", e.what());
  }
  if (!finite(mounting)) fail("mounting", "must be finite");
  if (scan_every > 0 && !world) fail("world", "is required for scans (scan_every > 0)");
  if (scan_timing == ScanTiming::kTrajectoryStamps && trajectory.empty()) {
    fail("scan_timing", "trajectory stamps need a trajectory path");
  }
  if (!std::isfinite(odom_rate_hz) || odom_rate_hz < 0.0 || odom_rate_hz > 10000.0) {
    fail("odom_rate_hz", "must be in [0, 10000]");
  }
  if (odom_rate_hz == 0.0 && scan_every == 0) {
    fail("odom_rate_hz", "0 (one odometry per scan) needs scans (scan_every > 0)");
  }
  const auto check_alpha = [](double v, const char* name) {
    if (!std::isfinite(v) || v < 0.0) fail(std::string("noise.") + name, "must be >= 0");
  };
  check_alpha(noise.alpha1, "alpha1");
  check_alpha(noise.alpha2, "alpha2");
  check_alpha(noise.alpha3, "alpha3");
  check_alpha(noise.alpha4, "alpha4");
  if (!std::isfinite(noise.scale_error) || noise.scale_error <= -1.0) {
    fail("noise.scale_error", "must be > -1");
  }
  if (!std::isfinite(noise.heading_drift)) fail("noise.heading_drift", "must be finite");
  if (robot_id.empty()) fail("robot_id", "must not be empty");
  if (sensor_id.empty()) fail("sensor_id", "must not be empty");
}

SimulatedRobot::SimulatedRobot(SimRobotOptions options)
    : options_(std::move(options)), odom_rng_(splitmix64(options_.seed)) {
  options_.validate();
  if (options_.waypoints.empty()) {
    build_trajectory_path();
  } else {
    build_waypoint_path();
  }
  start_ns_ = segments_.front().t0;
  end_ns_ = segments_.back().t1;
  last_stamp_ns_ = start_ns_;
  if (options_.odom_rate_hz > 0.0) {
    odom_period_ns_ = std::max<int64_t>(1, std::llround(1e9 / options_.odom_rate_hz));
  }
  if (options_.scan_every > 0) {
    scan_period_ns_ =
        std::llround(double{options_.lidar.scan_time} * 1e6) * 1000 * int64_t{options_.scan_every};
    scan_period_ns_ = std::max<int64_t>(1, scan_period_ns_);
    const auto lo = lidar_options(options_);
    if (options_.distortion) {
      sim::DeviceModel one = options_.lidar;
      one.beams = 1;
      one.angle_min = 0.0F;  // the beam's angle goes into the pose given to scan_at
      beam_lidar_.emplace(options_.world, one, options_.seed, lo);
    } else {
      lidar_.emplace(options_.world, options_.lidar, options_.seed, lo);
    }
  }
  odom_pose_ = pose_at_ns(start_ns_);
  last_true_pose_ = odom_pose_;
  last_odom_ns_ = start_ns_;
}

void SimulatedRobot::build_waypoint_path() {
  const auto& w = options_.waypoints;
  std::size_t first_move = 1;
  while (w[first_move] == w[0]) ++first_move;
  double heading = options_.initial_heading.value_or(
      std::atan2(w[first_move].y - w[0].y, w[first_move].x - w[0].x));
  Pose2D at{w[0].x, w[0].y, heading};
  int64_t t = options_.start_time.nanoseconds();
  for (std::size_t i = 1; i < w.size(); ++i) {
    const double dx = w[i].x - at.x;
    const double dy = w[i].y - at.y;
    const double dist = std::hypot(dx, dy);
    if (dist == 0.0) continue;
    const double turn = normalize_angle(std::atan2(dy, dx) - normalize_angle(at.theta));
    if (turn != 0.0) {
      const int64_t d = ceil_ns(std::abs(turn) / options_.max_angular_rate);
      Pose2D to = at;
      to.theta = at.theta + turn;
      segments_.push_back({t, t + d, at, to});
      t += d;
      at = to;
    }
    const int64_t d = ceil_ns(dist / options_.speed);
    Pose2D to{w[i].x, w[i].y, at.theta};
    segments_.push_back({t, t + d, at, to});
    t += d;
    at = to;
  }
}

void SimulatedRobot::build_trajectory_path() {
  const auto& tr = options_.trajectory;
  for (std::size_t i = 0; i + 1 < tr.size(); ++i) {
    Pose2D to = tr[i + 1].pose;
    to.theta = tr[i].pose.theta + normalize_angle(tr[i + 1].pose.theta - tr[i].pose.theta);
    segments_.push_back({tr[i].stamp.nanoseconds(), tr[i + 1].stamp.nanoseconds(), tr[i].pose, to});
  }
}

Pose2D SimulatedRobot::pose_at_ns(int64_t t) const {
  // Trajectory knots come back verbatim (theta too, even outside (-pi, pi]: real logs
  // have such angles); everything else is interpolated and normalized.
  const bool verbatim = !options_.trajectory.empty();
  if (t <= segments_.front().t0) {
    const Pose2D& p = segments_.front().from;
    return verbatim ? p : Pose2D{p.x, p.y, normalize_angle(p.theta)};
  }
  if (t >= segments_.back().t1) {
    if (!options_.trajectory.empty()) return options_.trajectory.back().pose;  // bit-exact
    const Pose2D& p = segments_.back().to;
    return {p.x, p.y, normalize_angle(p.theta)};
  }
  // The segment with t0 <= t < t1.
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](int64_t v, const Segment& s) { return v < s.t0; });
  const Segment& s = *(it - 1);
  if (t == s.t0)
    return verbatim ? s.from : Pose2D{s.from.x, s.from.y, normalize_angle(s.from.theta)};
  const double u = static_cast<double>(t - s.t0) / static_cast<double>(s.t1 - s.t0);
  return {s.from.x + (s.to.x - s.from.x) * u, s.from.y + (s.to.y - s.from.y) * u,
          normalize_angle(s.from.theta + (s.to.theta - s.from.theta) * u)};
}

Pose2D SimulatedRobot::true_pose_at(Time t) const { return pose_at_ns(t.nanoseconds()); }

std::optional<int64_t> SimulatedRobot::next_scan_ns() const {
  if (options_.scan_every == 0) return std::nullopt;
  if (options_.scan_timing == ScanTiming::kTrajectoryStamps) {
    const uint64_t k = scan_index_ * options_.scan_every;
    if (k >= options_.trajectory.size()) return std::nullopt;
    return options_.trajectory[k].stamp.nanoseconds();
  }
  const int64_t t = start_ns_ + static_cast<int64_t>(scan_index_) * scan_period_ns_;
  if (t > end_ns_) return std::nullopt;
  return t;
}

std::optional<int64_t> SimulatedRobot::next_odom_ns() const {
  if (odom_period_ns_ == 0) {
    if (!odom_for_scan_pending_) return std::nullopt;
    return next_scan_ns();
  }
  if (odom_done_) return std::nullopt;
  // The last one falls at the end of the path, on the period's grid or not.
  return std::min(end_ns_, start_ns_ + static_cast<int64_t>(odom_index_) * odom_period_ns_);
}

bool SimulatedRobot::finished() const { return !next_odom_ns() && !next_scan_ns(); }

double SimulatedRobot::progress() const {
  if (end_ns_ <= start_ns_) return 1.0;
  return std::clamp(
      static_cast<double>(last_stamp_ns_ - start_ns_) / static_cast<double>(end_ns_ - start_ns_),
      0.0, 1.0);
}

std::optional<RobotStep> SimulatedRobot::next() {
  const auto to = next_odom_ns();
  const auto ts = next_scan_ns();
  if (!to && !ts) return std::nullopt;
  if (to && (!ts || *to <= *ts)) {
    if (odom_period_ns_ == 0) {
      odom_for_scan_pending_ = false;
    } else {
      ++odom_index_;
      odom_done_ = *to == end_ns_;
    }
    return make_odometry(*to);
  }
  ++scan_index_;
  odom_for_scan_pending_ = true;
  return make_scan(*ts);
}

double SimulatedRobot::gaussian() {
  // Box-Muller from two 53-bit uniforms: portable and bit-reproducible for one engine.
  constexpr double kScale = 0x1.0p-53;
  const double u1 = 1.0 - static_cast<double>(odom_rng_() >> 11) * kScale;  // (0, 1]
  const double u2 = static_cast<double>(odom_rng_() >> 11) * kScale;        // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

void SimulatedRobot::record(int64_t t, const Pose2D& pose) {
  last_stamp_ns_ = t;
  const Time stamp = Time::from_nanoseconds(t);
  if (true_trajectory_.empty() || true_trajectory_.back().stamp != stamp) {
    true_trajectory_.push_back({stamp, pose});
  }
}

RobotStep SimulatedRobot::make_odometry(int64_t t) {
  const Pose2D truth = pose_at_ns(t);
  // Geometry: the exact split of the increment (also for tiny translations, so that a
  // noise-free odometry reproduces the path). Noise: a tiny translation is a pure rotation.
  const geometry::OdometryDelta exact = geometry::decompose(last_true_pose_, truth, kAnyTranslation,
                                                            geometry::AngleReduction::kNormalize);
  const geometry::OdometryDelta for_noise = geometry::decompose(
      last_true_pose_, truth, kPureRotation, geometry::AngleReduction::kNormalize);
  const double trans = exact.trans;
  const double rot1 = exact.rot1;
  const double rot2 = exact.rot2;
  const double nrot1 = for_noise.rot1;
  const double nrot2 = for_noise.rot2;

  const OdometryNoise& n = options_.noise;
  const double var1 = n.alpha1 * nrot1 * nrot1 + n.alpha2 * trans * trans;
  const double var2 = n.alpha3 * trans * trans + n.alpha4 * (nrot1 * nrot1 + nrot2 * nrot2);
  const double var3 = n.alpha1 * nrot2 * nrot2 + n.alpha2 * trans * trans;
  // Three draws per increment, always, so the stream does not depend on the path.
  const double e1 = gaussian();
  const double e2 = gaussian();
  const double e3 = gaussian();
  const double rot1_hat = rot1 - std::sqrt(var1) * e1;
  const double trans_hat = (trans - std::sqrt(var2) * e2) * (1.0 + n.scale_error);
  const double rot2_hat = rot2 - std::sqrt(var3) * e3 + n.heading_drift * trans;

  odom_pose_ = geometry::compose(odom_pose_, geometry::OdometryDelta{rot1_hat, trans_hat, rot2_hat},
                                 geometry::AngleReduction::kNormalize);

  RobotStep step;
  step.stamp = Time::from_nanoseconds(t);
  step.kind = StepKind::kOdometry;
  step.true_pose = truth;
  step.odom.header.stamp = step.stamp;
  step.odom.header.frame_id = "odom";
  step.odom.robot_id = options_.robot_id;
  step.odom.pose.pose = odom_pose_;
  const double dt = static_cast<double>(t - last_odom_ns_) / static_cast<double>(kNsPerS);
  if (dt > 0.0) {
    step.odom.twist.vx = trans_hat * std::cos(rot1_hat) / dt;
    step.odom.twist.vy = trans_hat * std::sin(rot1_hat) / dt;
    step.odom.twist.omega = (rot1_hat + rot2_hat) / dt;
  }
  last_true_pose_ = truth;
  last_odom_ns_ = t;
  ++odom_count_;
  record(t, truth);
  return step;
}

RobotStep SimulatedRobot::make_scan(int64_t t) {
  RobotStep step;
  step.stamp = Time::from_nanoseconds(t);
  step.kind = StepKind::kScan;
  step.true_pose = pose_at_ns(t);
  if (!options_.distortion) {
    step.scan = lidar_->scan_at(compose(step.true_pose, options_.mounting), step.stamp);
    // Every beam was cast at the stamp: say so, or a consumer that corrects motion
    // distortion (robot_node does by default) "corrects" a spin that never happened.
    step.scan.time_increment = 0.0F;
  } else {
    const sim::DeviceModel& m = options_.lidar;
    step.scan = sim::empty_scan(m, step.stamp, options_.laser_frame_id, options_.sensor_id);
    LaserScan& scan = step.scan;
    const double dt_ns = double{m.time_increment} * 1e9;
    for (uint32_t i = 0; i < m.beams; ++i) {
      const int64_t tb = t + std::llround(static_cast<double>(i) * dt_ns);
      const Pose2D lp = compose(pose_at_ns(tb), options_.mounting);
      const LaserScan one =
          beam_lidar_->scan_at({lp.x, lp.y, lp.theta + m.angle_of(i)}, Time::from_nanoseconds(tb));
      scan.ranges[i] = one.ranges[0];
    }
  }
  ++scan_count_;
  record(t, step.true_pose);
  return step;
}

}  // namespace sensornet::robot_sim

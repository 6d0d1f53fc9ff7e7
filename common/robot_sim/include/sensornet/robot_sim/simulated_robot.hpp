#pragma once
// A simulated mobile robot: drives a path (waypoints like a differential drive, or a
// reference trajectory followed exactly) through a ground-truth World and produces noisy
// wheel odometry (the odometry motion model) and lidar scans, as a stream of events in
// time order on a simulated nanosecond clock (odometry before a scan of the same stamp).
// Deterministic: the same options give bit-identical events. No DDS. Not thread-safe.
// See docs/simulated-robot.md for the path, timing, noise and scan semantics.
//
//   SimRobotOptions o;
//   o.world = world;
//   o.waypoints = {{0.6, 0.0}, {3.0, 0.0}, {3.0, 2.0}};
//   SimulatedRobot robot(o);
//   while (auto step = robot.next()) { ... step->kind, step->odom / step->scan ... }

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/messages/common.hpp"
#include "sensornet/messages/laser_scan.hpp"
#include "sensornet/messages/odometry.hpp"
#include "sensornet/sim/device_model.hpp"
#include "sensornet/sim/simulated_lidar.hpp"
#include "sensornet/sim/world.hpp"

namespace sensornet::robot_sim {

struct OdometryNoise {
  double alpha1 = 0.02;        // rotation variance per rotation^2 (rad^2/rad^2)
  double alpha2 = 0.01;        // rotation variance per translation^2 (rad^2/m^2)
  double alpha3 = 0.02;        // translation variance per translation^2 (m^2/m^2)
  double alpha4 = 0.001;       // translation variance per rotation^2 (m^2/rad^2)
  double scale_error = 0.0;    // systematic: measured translation = (1 + this) * noisy
  double heading_drift = 0.0;  // systematic: rad of extra rotation per metre travelled

  static OdometryNoise none() { return {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}; }
};

enum class ScanTiming {
  kPeriodic,          // every scan_every * model.scan_time
  kTrajectoryStamps,  // at the reference trajectory's stamps (trajectory paths only)
};

struct SimRobotOptions {
  // Ground truth. Required unless scan_every == 0.
  std::shared_ptr<const sim::World> world;

  // The path: exactly one of the two.
  std::vector<Point2D> waypoints;         // at least two; driven as a differential drive
  std::vector<TimedPose2D> trajectory;    // at least two, stamps strictly increasing
  double speed = 0.5;                     // m/s, > 0 (waypoints)
  double max_angular_rate = 1.0;          // rad/s, > 0 (waypoints: turning on the spot)
  std::optional<double> initial_heading;  // rad (waypoints); default: facing waypoints[1]
  Time start_time;                        // stamp of the start (waypoints)

  // Lidar.
  sim::DeviceModel lidar = sim::DeviceModel::utm_30lx();
  Pose2D mounting;          // lidar pose in the robot frame
  uint32_t scan_every = 1;  // a scan every this many device periods; 0 = no scans
  ScanTiming scan_timing = ScanTiming::kPeriodic;
  bool distortion = false;  // simulate the spinning mirror (docs/simulated-robot.md)
  bool lidar_noise = true;  // false: exact ranges (still rounded to the resolution)
  std::string sensor_id = "robot";
  std::string laser_frame_id = "robot_laser";

  // Odometry.
  double odom_rate_hz = 50.0;  // >= 0; 0 = one odometry message per scan
  OdometryNoise noise;
  std::string robot_id = "robot";

  uint64_t seed = 1;

  // Throws std::invalid_argument naming the first bad field ("SimRobotOptions.speed: ...").
  void validate() const;
};

enum class StepKind { kOdometry, kScan };

struct RobotStep {
  Time stamp;
  StepKind kind = StepKind::kOdometry;
  Odometry odom;     // kind == kOdometry (empty otherwise)
  LaserScan scan;    // kind == kScan (empty otherwise)
  Pose2D true_pose;  // the robot's true pose at `stamp` (robot frame, not the lidar's)
};

class SimulatedRobot {
 public:
  // Validates the options (std::invalid_argument naming the field).
  explicit SimulatedRobot(SimRobotOptions options);

  // The next event in time order; std::nullopt once the path is done.
  std::optional<RobotStep> next();
  bool finished() const;

  // The true pose at any time (clamped to the path's start and end).
  Pose2D true_pose_at(Time t) const;
  // The true poses at every stamp emitted so far (one entry per distinct stamp).
  const std::vector<TimedPose2D>& true_trajectory() const { return true_trajectory_; }
  // The current accumulated odometry pose.
  const Pose2D& odometry_pose() const { return odom_pose_; }

  Time start_time() const { return Time::from_nanoseconds(start_ns_); }
  Time end_time() const { return Time::from_nanoseconds(end_ns_); }
  // Fraction of the path's duration done, by the stamp of the last event (0..1).
  double progress() const;
  uint64_t odometry_count() const { return odom_count_; }
  uint64_t scan_count() const { return scan_count_; }
  const SimRobotOptions& options() const { return options_; }

 private:
  struct Segment {  // one piece of the path: pose linear in time from `from` to `to`
    int64_t t0 = 0;
    int64_t t1 = 0;
    Pose2D from;
    Pose2D to;  // to.theta unwrapped relative to from.theta
  };

  void build_waypoint_path();
  void build_trajectory_path();
  Pose2D pose_at_ns(int64_t t) const;
  std::optional<int64_t> next_odom_ns() const;
  std::optional<int64_t> next_scan_ns() const;
  RobotStep make_odometry(int64_t t);
  RobotStep make_scan(int64_t t);
  double gaussian();
  void record(int64_t t, const Pose2D& pose);

  SimRobotOptions options_;
  std::vector<Segment> segments_;
  int64_t start_ns_ = 0;
  int64_t end_ns_ = 0;
  int64_t odom_period_ns_ = 0;         // 0: one per scan
  int64_t scan_period_ns_ = 0;         // 0: no periodic scans
  uint64_t odom_index_ = 0;            // next odometry event (periodic)
  uint64_t scan_index_ = 0;            // next scan event
  bool odom_for_scan_pending_ = true;  // odom_rate_hz == 0: odometry before scan_index_
  bool odom_done_ = false;             // periodic: the odometry at the end was emitted
  int64_t last_stamp_ns_ = 0;

  std::optional<sim::SimulatedLidar> lidar_;       // instantaneous scans
  std::optional<sim::SimulatedLidar> beam_lidar_;  // distortion: one beam at a time
  std::mt19937_64 odom_rng_;
  Pose2D odom_pose_;
  Pose2D last_true_pose_;
  int64_t last_odom_ns_ = 0;
  uint64_t odom_count_ = 0;
  uint64_t scan_count_ = 0;
  std::vector<TimedPose2D> true_trajectory_;
};

// theta wrapped into (-pi, pi]; values already in range are returned unchanged.
using geometry::normalize_angle;
// a ⊕ b with the heading normalized (normalize_angle): how the lidar pose
// true_pose ⊕ mounting is made.
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  return geometry::compose(a, b, geometry::AngleReduction::kNormalize);
}

// Real logs do not always have increasing timestamps: Intel's corrected log has 4 FLASER
// lines stamped earlier than the line before; Orebro's are all 0.
enum class UnorderedStamps {
  kSkip,     // drop a pose whose stamp is not after the last kept one (counted)
  kError,    // throw std::runtime_error naming the file and the scan
  kByIndex,  // ignore the timestamps: pose k is stamped k * index_period
};

struct CarmenTrajectoryOptions {
  UnorderedStamps unordered = UnorderedStamps::kSkip;
  double index_period = 1.0;  // s, > 0 (kByIndex)
};

struct CarmenTrajectoryStats {
  std::size_t flaser = 0;           // FLASER lines read
  std::size_t skipped = 0;          // dropped for their stamp (kSkip)
  std::size_t first_unordered = 0;  // index of the first out-of-order line (if any)
  bool restamped = false;           // kByIndex was needed
};

// The reference trajectory of a corrected CARMEN log: the pose (x y theta) and the
// timestamp of each FLASER line, in file order (ROBOTLASER1 lines are skipped), stamped
// Time::from_seconds(timestamp). kByIndex restamps only a log whose stamps are not
// strictly increasing. Throws std::runtime_error naming the file (unreadable, fewer than
// two poses left, or kError on an unordered log).
std::vector<TimedPose2D> load_carmen_trajectory(const std::filesystem::path& log,
                                                const CarmenTrajectoryOptions& options = {},
                                                CarmenTrajectoryStats* stats = nullptr);

}  // namespace sensornet::robot_sim

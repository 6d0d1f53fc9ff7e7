#pragma once
// A simulated mobile robot: it drives a path through a ground-truth World and produces
// wheel odometry (with the odometry motion model's noise) and lidar scans (exact ray
// casting plus the device's noise), as a stream of time-ordered events. No DDS: the
// tests, the scenario runner and the sensornet-sim-robot node all use it as is.
//
//   SimRobotOptions o;
//   o.world = world;
//   o.waypoints = {{0.6, 0.0}, {3.0, 0.0}, {3.0, 2.0}};
//   SimulatedRobot robot(o);
//   while (auto step = robot.next()) { ... step->kind, step->odom / step->scan ... }
//
// Path. Either
//   - waypoints, driven like a differential drive: the robot starts on waypoints[0]
//     (heading `initial_heading`, default: facing waypoints[1]), and for each next
//     waypoint turns on the spot to face it at `max_angular_rate`, then drives to it in a
//     straight line at `speed`. Speed changes are instantaneous (no acceleration
//     limits). It stops on the last waypoint (it keeps its heading there). Or
//   - a reference trajectory (timestamped poses, e.g. a corrected CARMEN log's, see
//     load_carmen_trajectory() below), followed exactly: at each trajectory stamp the
//     true pose is the given pose, bit for bit (theta as given, even outside (-pi, pi]);
//     between stamps x, y and theta are interpolated linearly (theta the short way round,
//     then normalized). Stamps must increase strictly. Note that linear interpolation
//     between poses seconds apart may move the robot sideways (not like a differential
//     drive); the odometry model handles that (rot1 != 0).
//
// Time. Everything runs on a simulated clock in integer nanoseconds. Waypoint paths
// start at `start_time`; trajectories at their first stamp (start_time is ignored).
// Odometry events fall at start + k * odometry period while before the end of the path,
// plus one at the end itself (so the odometry ends where the path does); scan events at
// start + k * scan period (see below) while the stamp is <= the end of the path. An odometry event
// and a scan event with the same stamp come odometry first, so the odometry up to a scan's stamp is
// known when the scan arrives.
//
// Odometry. One message every 1/odom_rate_hz s (default 50 Hz), or, with odom_rate_hz =
// 0, one per scan at the scan's stamp. The odometry starts at the true start pose and
// integrates noisy increments: for each period the true increment is split into (rot1,
// trans, rot2) and each part is perturbed with the odometry motion model of Thrun,
// Burgard and Fox, "Probabilistic Robotics", table 5.6 (variances, as in the book):
//   rot1^  = rot1  - e1,  e1 ~ N(0, alpha1 rot1^2 + alpha2 trans^2)
//   trans^ = trans - e2,  e2 ~ N(0, alpha3 trans^2 + alpha4 rot1^2 + alpha4 rot2^2)
//   rot2^  = rot2  - e3,  e3 ~ N(0, alpha1 rot2^2 + alpha2 trans^2)
// then a systematic error: trans^ *= (1 + scale_error), rot2^ += heading_drift * trans.
// Below 1e-6 m of translation the increment is a pure rotation (rot1 = 0), so turning
// on the spot does not get a meaningless rot1. NB: the model's variances grow with the
// square of each increment, so for a given path the accumulated drift scales with the
// increment length (1/odom_rate_hz): a straight run of L metres in steps of d metres
// ends with a heading variance of 2 alpha2 L d and an along-track variance of
// alpha3 L d. Choose the alphas for the odometry rate in use. The message: pose.pose =
// accumulated noisy odometry (header.frame_id "odom"), covariance all zero, twist =
// the noisy increment over the period in the robot frame (vx, vy, omega).
//
// Scans. The lidar stands at `mounting` in the robot frame (pose true_pose o mounting).
// Period: model.scan_time (rounded to whole microseconds; 25 ms for the UTM-30LX) times
// `scan_every` (0 = no scans). With scan_timing = kTrajectoryStamps (trajectory paths
// only) the scans fall exactly at the trajectory's stamps instead. header.stamp is the
// time of beam 0; scan_time is the model's, time_increment too when the scan spins (so
// that motion distortion can be corrected downstream) and 0 when it is instantaneous.
//   distortion = false (default): the scan is instantaneous: every beam is cast from
//     the pose at the stamp; it equals sim::SimulatedLidar::scan_at(true_pose o
//     mounting, stamp) of a SimulatedLidar seeded with `seed` that made the same earlier
//     scans, except that time_increment is 0 (all beams at the stamp, so downstream
//     motion correction leaves it alone).
//   distortion = true: the lidar spins: beam i is cast at stamp + i * time_increment
//     from the (exact, path-interpolated) pose at that time, with the walkers at that
//     time. The noise draws are the same as without distortion, so a robot standing
//     still gives identical scans either way.
//
// Deterministic: the lidar noise comes from SimulatedLidar seeded with `seed`, the
// odometry noise from std::mt19937_64 seeded with splitmix64(seed) and a Box-Muller
// transform of its own; the same options give bit-identical events.
//
// Not thread-safe.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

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
  std::vector<Point2D> waypoints;         // at least two; driven as described above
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
  bool distortion = false;  // simulate the spinning mirror (see above)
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
double normalize_angle(double theta);
// a o b: pose b given in the frame of pose a, expressed in a's parent frame.
Pose2D compose(const Pose2D& a, const Pose2D& b);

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

// SimulatedRobot in synthetic worlds: options, event order, odometry noise against the
// motion model's predictions, determinism, waypoint paths, scans and motion distortion.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "sensornet/robot_sim/simulated_robot.hpp"

namespace sensornet::robot_sim {
namespace {

constexpr double kPi = std::numbers::pi;

// A 10 m x 10 m room centred on the origin: wall cells all around, so the inner faces of
// the walls are at x, y = +-4.95.
std::shared_ptr<const sim::World> box_world() {
  OccupancyGrid g;
  g.resolution = 0.05;
  g.width = 200;
  g.height = 200;
  g.origin = {-5.0, -5.0, 0.0};
  g.data.assign(200 * 200, OccupancyGrid::kFree);
  for (uint32_t i = 0; i < 200; ++i) {
    g.data[i] = g.data[199 * 200 + i] = OccupancyGrid::kOccupied;
    g.data[i * 200] = g.data[i * 200 + 199] = OccupancyGrid::kOccupied;
  }
  return std::make_shared<sim::World>(g);
}

std::vector<RobotStep> drive(SimulatedRobot& robot) {
  std::vector<RobotStep> steps;
  while (auto s = robot.next()) steps.push_back(std::move(*s));
  return steps;
}

double angle_diff(double a, double b) { return normalize_angle(a - b); }

void expect_invalid(const std::function<void(SimRobotOptions&)>& change, const std::string& field) {
  SimRobotOptions o;
  o.world = box_world();
  o.waypoints = {{0, 0}, {1, 0}};
  change(o);
  try {
    SimulatedRobot robot(o);
    ADD_FAILURE() << "no error for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SimRobotOptions." + field), std::string::npos)
        << e.what();
  }
}

TEST(SimRobotOptions, ErrorsNameTheField) {
  expect_invalid([](auto& o) { o.waypoints.clear(); }, "waypoints");
  expect_invalid([](auto& o) { o.trajectory = {{{0, 0}, {}}, {{1, 0}, {}}}; }, "waypoints");
  expect_invalid([](auto& o) { o.waypoints = {{0, 0}}; }, "waypoints");
  expect_invalid([](auto& o) { o.waypoints = {{1, 1}, {1, 1}}; }, "waypoints");
  expect_invalid(
      [](auto& o) {
        o.waypoints.clear();
        o.trajectory = {{{1, 0}, {}}, {{1, 0}, {1, 0, 0}}};
      },
      "trajectory");
  expect_invalid([](auto& o) { o.speed = 0.0; }, "speed");
  expect_invalid([](auto& o) { o.max_angular_rate = -1.0; }, "max_angular_rate");
  expect_invalid([](auto& o) { o.lidar.beams = 0; }, "lidar");
  expect_invalid([](auto& o) { o.world = nullptr; }, "world");
  expect_invalid([](auto& o) { o.scan_timing = ScanTiming::kTrajectoryStamps; }, "scan_timing");
  expect_invalid(
      [](auto& o) {
        o.odom_rate_hz = 0.0;
        o.scan_every = 0;
      },
      "odom_rate_hz");
  expect_invalid([](auto& o) { o.noise.alpha3 = -0.1; }, "noise.alpha3");
  expect_invalid([](auto& o) { o.noise.scale_error = -1.0; }, "noise.scale_error");
  expect_invalid([](auto& o) { o.robot_id.clear(); }, "robot_id");
  // No world is fine without scans.
  SimRobotOptions o;
  o.waypoints = {{0, 0}, {1, 0}};
  o.scan_every = 0;
  EXPECT_NO_THROW(SimulatedRobot{o});
}

TEST(SimulatedRobot, EventsComeInTimeOrderOdometryFirst) {
  SimRobotOptions o;
  o.world = box_world();
  o.waypoints = {{0, 0}, {1, 0}};  // 2 s at 0.5 m/s
  o.lidar = sim::DeviceModel::urg_04lx_ug01();
  o.scan_every = 1;  // URG: 100 ms
  SimulatedRobot robot(o);
  const auto steps = drive(robot);
  EXPECT_TRUE(robot.finished());
  std::size_t odom = 0;
  std::size_t scans = 0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    (steps[i].kind == StepKind::kOdometry ? odom : scans)++;
    if (i == 0) continue;
    ASSERT_LE(steps[i - 1].stamp, steps[i].stamp);
    if (steps[i - 1].stamp == steps[i].stamp) {
      EXPECT_EQ(steps[i - 1].kind, StepKind::kOdometry);
      EXPECT_EQ(steps[i].kind, StepKind::kScan);
    }
  }
  EXPECT_EQ(odom, 101U);  // 0, 20 ms, ..., 2 s
  EXPECT_EQ(scans, 21U);  // 0, 100 ms, ..., 2 s
  EXPECT_EQ(robot.odometry_count(), 101U);
  EXPECT_EQ(robot.scan_count(), 21U);
  EXPECT_EQ(robot.true_trajectory().size(), 101U);  // scan stamps coincide with odometry's
  EXPECT_DOUBLE_EQ(robot.progress(), 1.0);
  EXPECT_EQ(robot.end_time().nanoseconds(), 2'000'000'000);
}

TEST(SimulatedRobot, OneOdometryPerScanWhenTheRateIsZero) {
  SimRobotOptions o;
  o.world = box_world();
  o.waypoints = {{0, 0}, {0.5, 0}};
  o.lidar = sim::DeviceModel::urg_04lx_ug01();
  o.odom_rate_hz = 0.0;
  SimulatedRobot robot(o);
  const auto steps = drive(robot);
  ASSERT_EQ(steps.size(), 22U);  // 11 scans (0..1 s), each preceded by its odometry
  for (std::size_t i = 0; i < steps.size(); i += 2) {
    EXPECT_EQ(steps[i].kind, StepKind::kOdometry);
    EXPECT_EQ(steps[i + 1].kind, StepKind::kScan);
    EXPECT_EQ(steps[i].stamp, steps[i + 1].stamp);
    EXPECT_EQ(steps[i].stamp.nanoseconds(), static_cast<int64_t>(i / 2) * 100'000'000);
  }
}

TEST(SimulatedRobot, ZeroNoiseOdometryEqualsTheTruePoseAtEveryStep) {
  SimRobotOptions o;
  o.waypoints = {{0, 0}, {2, 0}, {2, 2}, {-1, 2.5}, {0, 0}, {0.3, -1}};
  o.scan_every = 0;
  o.noise = OdometryNoise::none();
  o.start_time = Time{1000, 5};
  SimulatedRobot robot(o);
  std::size_t n = 0;
  while (auto s = robot.next()) {
    ASSERT_EQ(s->kind, StepKind::kOdometry);
    const Pose2D& p = s->odom.pose.pose;
    ASSERT_NEAR(p.x, s->true_pose.x, 1e-9) << "step " << n;
    ASSERT_NEAR(p.y, s->true_pose.y, 1e-9) << "step " << n;
    ASSERT_NEAR(angle_diff(p.theta, s->true_pose.theta), 0.0, 1e-9) << "step " << n;
    EXPECT_EQ(s->odom.robot_id, "robot");
    EXPECT_EQ(s->odom.header.stamp, s->stamp);
    ++n;
  }
  EXPECT_GT(n, 1000U);
}

TEST(SimulatedRobot, SystematicScaleErrorAndHeadingDrift) {
  SimRobotOptions o;
  o.waypoints = {{0, 0}, {10, 0}};
  o.speed = 1.0;
  o.scan_every = 0;
  o.noise = OdometryNoise::none();
  o.noise.scale_error = 0.02;
  SimulatedRobot robot(o);
  drive(robot);
  EXPECT_NEAR(robot.odometry_pose().x, 10.2, 1e-9);
  EXPECT_NEAR(robot.odometry_pose().y, 0.0, 1e-9);

  o.noise = OdometryNoise::none();
  o.noise.heading_drift = 0.01;  // rad/m
  SimulatedRobot drifting(o);
  drive(drifting);
  EXPECT_NEAR(drifting.odometry_pose().theta, 0.1, 1e-9);
  EXPECT_NEAR(drifting.true_trajectory().back().pose.theta, 0.0, 1e-12);
}

// A straight 10 m run at 1 m/s with odometry at 50 Hz: 500 increments of d = 0.02 m with
// rot1 = rot2 = 0. The model (table 5.6) then predicts: each increment's rotation error
// is e1 + e3 with variance 2 alpha2 d^2, so the final heading error has variance
// 2 alpha2 d^2 N; the measured path length sum(trans^) has variance alpha3 d^2 N.
TEST(SimulatedRobot, OdometryNoiseMatchesTheMotionModelOnAStraightRun) {
  constexpr int kSeeds = 1000;  // relative std of a sample variance: sqrt(2 / 999) = 4.5 %
  SimRobotOptions o;
  o.waypoints = {{0, 0}, {10, 0}};
  o.speed = 1.0;
  o.odom_rate_hz = 50.0;
  o.scan_every = 0;
  o.noise = {0.1, 0.05, 0.05, 0.1, 0.0, 0.0};  // alpha1, alpha4 do not act: no rotation
  const double d = 0.02;
  const double n = 500.0;
  const double heading_var = 2.0 * o.noise.alpha2 * d * d * n;  // 0.02 rad^2
  const double length_var = o.noise.alpha3 * d * d * n;         // 0.01 m^2

  std::vector<double> heading;
  std::vector<double> length;
  // RMS position error at 2.5, 5 and 10 m.
  std::vector<double> err2(3, 0.0);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    o.seed = static_cast<uint64_t>(seed);
    SimulatedRobot robot(o);
    double sum = 0.0;
    Pose2D prev = robot.odometry_pose();
    while (auto s = robot.next()) {
      const Pose2D& p = s->odom.pose.pose;
      sum += std::hypot(p.x - prev.x, p.y - prev.y);
      prev = p;
      const double x = s->true_pose.x;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(x - 2.5 * std::pow(2.0, k)) < 1e-9) {
          err2[static_cast<std::size_t>(k)] +=
              std::pow(p.x - x, 2) + std::pow(p.y - s->true_pose.y, 2);
        }
      }
    }
    ASSERT_EQ(robot.odometry_count(), 501U);
    heading.push_back(robot.odometry_pose().theta);
    length.push_back(sum);
  }
  const auto stats = [](const std::vector<double>& v, double& mean, double& var) {
    mean = 0.0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    var = 0.0;
    for (double x : v) var += (x - mean) * (x - mean);
    var /= static_cast<double>(v.size() - 1);
  };
  double mean = 0.0;
  double var = 0.0;
  stats(heading, mean, var);
  std::printf("final heading error: mean %.5f rad, variance %.5f rad^2 (model %.5f)\n", mean, var,
              heading_var);
  EXPECT_NEAR(var, heading_var, 0.15 * heading_var) << "heading variance, rad^2";
  EXPECT_LT(std::abs(mean), 3.0 * std::sqrt(heading_var / kSeeds)) << "heading bias, rad";
  stats(length, mean, var);
  std::printf("path length: mean %.5f m, variance %.5f m^2 (model %.5f)\n", mean, var, length_var);
  EXPECT_NEAR(var, length_var, 0.15 * length_var) << "path length variance, m^2";
  EXPECT_LT(std::abs(mean - 10.0), 3.0 * std::sqrt(length_var / kSeeds)) << "length bias, m";
  // The drift grows with the distance driven (cross-track error from the heading error
  // grows like L^1.5, along-track like L^0.5).
  const double rms25 = std::sqrt(err2[0] / kSeeds);
  const double rms5 = std::sqrt(err2[1] / kSeeds);
  const double rms10 = std::sqrt(err2[2] / kSeeds);
  std::printf("RMS position error at 2.5 / 5 / 10 m: %.4f / %.4f / %.4f m\n", rms25, rms5, rms10);
  EXPECT_GT(rms5, 1.5 * rms25);
  EXPECT_GT(rms10, 1.5 * rms5);
  EXPECT_GT(rms25, 0.0);
}

TEST(SimulatedRobot, SameSeedSameOutputDifferentSeedDifferent) {
  SimRobotOptions o;
  o.world = box_world();
  o.waypoints = {{0, 0}, {1, 0}, {1, 1}};
  o.scan_every = 8;  // 200 ms
  o.distortion = true;
  SimulatedRobot a(o);
  SimulatedRobot b(o);
  o.seed = 2;
  SimulatedRobot c(o);
  const auto sa = drive(a);
  const auto sb = drive(b);
  const auto sc = drive(c);
  ASSERT_EQ(sa.size(), sb.size());
  ASSERT_EQ(sa.size(), sc.size());
  std::size_t scans = 0;
  bool odom_differs = false;
  bool scan_differs = false;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].stamp, sb[i].stamp);
    EXPECT_EQ(sa[i].odom, sb[i].odom);
    EXPECT_EQ(sa[i].scan, sb[i].scan);
    EXPECT_EQ(sa[i].true_pose, sc[i].true_pose);  // the path does not depend on the seed
    odom_differs = odom_differs || sa[i].odom.pose != sc[i].odom.pose;
    scan_differs = scan_differs || sa[i].scan.ranges != sc[i].scan.ranges;
    scans += sa[i].kind == StepKind::kScan ? 1U : 0U;
  }
  EXPECT_GT(scans, 10U);
  EXPECT_TRUE(odom_differs);
  EXPECT_TRUE(scan_differs);
}

TEST(SimulatedRobot, WaypointPathPassesEveryWaypointWithinLimits) {
  SimRobotOptions o;
  o.waypoints = {{0, 0}, {3, 0}, {3, 2}, {1, 3}, {1, 3}, {-2, -1}};
  o.speed = 0.7;
  o.max_angular_rate = 0.8;
  o.scan_every = 0;
  SimulatedRobot robot(o);
  drive(robot);
  const auto& tr = robot.true_trajectory();
  ASSERT_GT(tr.size(), 100U);
  EXPECT_EQ(tr.front().pose, (Pose2D{0, 0, 0}));  // facing waypoint 1: no turn at the start
  for (const auto& w : o.waypoints) {
    double best = 1e9;
    for (const auto& p : tr) best = std::min(best, std::hypot(p.pose.x - w.x, p.pose.y - w.y));
    EXPECT_LE(best, 0.01) << "waypoint (" << w.x << ", " << w.y << ")";
  }
  EXPECT_NEAR(tr.back().pose.x, -2.0, 1e-12);
  EXPECT_NEAR(tr.back().pose.y, -1.0, 1e-12);
  double expected = 0.0;  // the path's duration: legs at speed, turns at the rate
  double heading = 0.0;
  for (std::size_t i = 1; i < o.waypoints.size(); ++i) {
    const double dx = o.waypoints[i].x - o.waypoints[i - 1].x;
    const double dy = o.waypoints[i].y - o.waypoints[i - 1].y;
    if (dx == 0 && dy == 0) continue;
    const double target = std::atan2(dy, dx);
    expected += std::abs(angle_diff(target, heading)) / o.max_angular_rate;
    expected += std::hypot(dx, dy) / o.speed;
    heading = target;
  }
  const double duration =
      static_cast<double>(robot.end_time().nanoseconds() - robot.start_time().nanoseconds()) * 1e-9;
  EXPECT_NEAR(duration, expected, 1e-7);
  bool turned_in_place = false;
  for (std::size_t i = 1; i < tr.size(); ++i) {
    const double dt =
        static_cast<double>(tr[i].stamp.nanoseconds() - tr[i - 1].stamp.nanoseconds()) * 1e-9;
    const double ds = std::hypot(tr[i].pose.x - tr[i - 1].pose.x, tr[i].pose.y - tr[i - 1].pose.y);
    const double dth = std::abs(angle_diff(tr[i].pose.theta, tr[i - 1].pose.theta));
    ASSERT_LE(ds / dt, o.speed * (1 + 1e-9)) << "step " << i;
    ASSERT_LE(dth / dt, o.max_angular_rate * (1 + 1e-9)) << "step " << i;
    if (ds == 0.0 && dth > 0.0) turned_in_place = true;
    // A differential drive: it either turns on the spot or drives straight ahead.
    if (ds > 1e-12 && dth < 1e-12) {
      const double dir =
          std::atan2(tr[i].pose.y - tr[i - 1].pose.y, tr[i].pose.x - tr[i - 1].pose.x);
      ASSERT_NEAR(angle_diff(dir, tr[i].pose.theta), 0.0, 1e-6) << "step " << i;
    }
  }
  EXPECT_TRUE(turned_in_place);
}

TEST(SimulatedRobot, InstantaneousScansEqualSimulatedLidarAtTheMountedPose) {
  const auto world = box_world();
  SimRobotOptions o;
  o.world = world;
  o.waypoints = {{0, 0}, {1.5, 0}, {1.5, 1}};
  o.mounting = {0.2, 0.05, 0.1};
  o.scan_every = 4;
  o.seed = 7;
  o.sensor_id = "robot7";
  SimulatedRobot robot(o);
  sim::SimulatedLidar reference(world, sim::DeviceModel::utm_30lx(), 7,
                                {.sensor_id = "robot7", .frame_id = "robot_laser", .noise = true});
  std::size_t scans = 0;
  while (auto s = robot.next()) {
    if (s->kind != StepKind::kScan) continue;
    ++scans;
    const Pose2D& p = s->true_pose;
    const Pose2D lidar_pose{p.x + std::cos(p.theta) * 0.2 - std::sin(p.theta) * 0.05,
                            p.y + std::sin(p.theta) * 0.2 + std::cos(p.theta) * 0.05,
                            p.theta + 0.1};
    LaserScan expected = reference.scan_at(compose(p, o.mounting), s->stamp);
    expected.time_increment = 0.0F;  // instantaneous: every beam at the stamp
    ASSERT_EQ(s->scan, expected) << "scan " << scans;
    EXPECT_NEAR(compose(p, o.mounting).x, lidar_pose.x, 1e-12);
    EXPECT_NEAR(compose(p, o.mounting).y, lidar_pose.y, 1e-12);
    EXPECT_NEAR(angle_diff(compose(p, o.mounting).theta, lidar_pose.theta), 0.0, 1e-12);
    EXPECT_EQ(s->scan.sensor_id, "robot7");
    EXPECT_EQ(s->scan.header.stamp, s->stamp);
    EXPECT_FLOAT_EQ(s->scan.scan_time, 0.025F);
    EXPECT_FLOAT_EQ(s->scan.time_increment, 0.0F);
    EXPECT_EQ(s->scan.ranges.size(), 1081U);
  }
  EXPECT_GT(scans, 50U);
}

// A trajectory in which the robot stands still or turns: exact timings, no path noise.
SimRobotOptions trajectory_options(const Pose2D& a, const Pose2D& b, double seconds) {
  SimRobotOptions o;
  o.world = box_world();
  o.trajectory = {{Time{}, a}, {Time::from_seconds(seconds), b}};
  o.scan_every = 20;  // every 0.5 s
  return o;
}

TEST(SimulatedRobot, DistortionChangesNothingWhenStandingStill) {
  SimRobotOptions o = trajectory_options({1, 0.5, 0.3}, {1, 0.5, 0.3}, 1.0);
  SimulatedRobot instantaneous(o);
  o.distortion = true;
  SimulatedRobot distorted(o);
  const auto a = drive(instantaneous);
  const auto b = drive(distorted);
  ASSERT_EQ(a.size(), b.size());
  std::size_t scans = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    // The same ranges, noise draws included; only the beam timing says which one spun.
    LaserScan spun = b[i].scan;
    if (a[i].kind == StepKind::kScan) {
      EXPECT_FLOAT_EQ(a[i].scan.time_increment, 0.0F);
      EXPECT_GT(spun.time_increment, 0.0F);
      spun.time_increment = 0.0F;
    }
    EXPECT_EQ(a[i].scan, spun);
    scans += a[i].kind == StepKind::kScan ? 1U : 0U;
  }
  EXPECT_EQ(scans, 3U);
}

// Noise-free range from (x, y) along `angle` to the top wall (y = 4.95), for angles
// that hit it.
double to_top_wall(double y, double angle) { return (4.95 - y) / std::sin(angle); }

TEST(SimulatedRobot, DistortionWhileRotatingShiftsLaterBeamsByTheTurn) {
  const double omega = 2.0;  // rad/s, counter-clockwise
  SimRobotOptions o = trajectory_options({1, 0.5, 0.0}, {1, 0.5, omega}, 1.0);
  o.lidar_noise = false;
  SimulatedRobot instantaneous(o);
  o.distortion = true;
  SimulatedRobot distorted(o);
  const auto a = drive(instantaneous);
  const auto b = drive(distorted);
  ASSERT_EQ(a[1].kind, StepKind::kScan);  // the scan at t = 0 (after its odometry)
  const LaserScan& still = a[1].scan;
  const LaserScan& spun = b[1].scan;
  ASSERT_EQ(spun.ranges.size(), 1081U);
  const auto& m = o.lidar;
  // Beam 0 is taken at the stamp: identical.
  EXPECT_EQ(spun.ranges[0], still.ranges[0]);
  // The last beam (+135 deg) comes 1080 time increments (18.75 ms) later, when the robot
  // has turned by omega * 18.75 ms = 0.0375 rad: it hits the top wall further along.
  const double t_last = 1080.0 * double{spun.time_increment};
  EXPECT_NEAR(t_last, 0.01875, 1e-6);
  const double a_last = m.angle_of(1080);
  EXPECT_NEAR(still.ranges[1080], to_top_wall(0.5, a_last), 0.0011);
  EXPECT_NEAR(spun.ranges[1080], to_top_wall(0.5, a_last + omega * t_last), 0.0011);
  const double expected_change =
      to_top_wall(0.5, a_last + omega * t_last) - to_top_wall(0.5, a_last);
  EXPECT_GT(expected_change, 0.2);  // 6.293 m -> 6.544 m
  EXPECT_NEAR(spun.ranges[1080] - still.ranges[1080], expected_change, 0.002);
  // Every beam i was cast at the heading reached at i * time_increment.
  const sim::World& world = *o.world;
  for (uint32_t i = 0; i < 1081; i += 20) {
    const double t = static_cast<double>(i) * double{spun.time_increment};
    const double r = world.cast(1.0, 0.5, omega * t + m.angle_of(i), m.range_max);
    EXPECT_NEAR(spun.ranges[i], r, 0.0011) << "beam " << i;
  }
}

TEST(SimulatedRobot, DistortionWhileDrivingShortensTheForwardBeam) {
  const double v = 1.0;  // m/s towards the wall at x = 4.95
  SimRobotOptions o = trajectory_options({0, 0.3, 0}, {2, 0.3, 0}, 2.0);
  o.lidar_noise = false;
  SimulatedRobot instantaneous(o);
  o.distortion = true;
  SimulatedRobot distorted(o);
  const auto a = drive(instantaneous);
  const auto b = drive(distorted);
  for (std::size_t i = 0; i < a.size(); ++i) {
    // The last scan's beams would fall after the end of the path (where it stops).
    if (a[i].kind != StepKind::kScan || a[i].stamp.seconds() > 1.9) continue;
    const double x = a[i].true_pose.x;
    const double t540 = 540.0 * double{b[i].scan.time_increment};  // the forward beam
    EXPECT_NEAR(a[i].scan.ranges[540], 4.95 - x, 0.0011);
    EXPECT_NEAR(b[i].scan.ranges[540], 4.95 - x - v * t540, 0.0011);
    EXPECT_NEAR(a[i].scan.ranges[540] - b[i].scan.ranges[540], v * t540, 0.002);  // 9.4 mm
  }
}

TEST(SimulatedRobot, ScansAtTrajectoryStampsReproduceTheTrajectory) {
  SimRobotOptions o;
  o.world = box_world();
  o.trajectory = {{Time{10, 0}, {0, 0, 0}},
                  {Time{10, 700'000'000}, {0.5, 0.1, 0.4}},
                  {Time{12, 123}, {1.0, -0.2, -3.1}},
                  {Time{13, 0}, {1.2, -0.2, 3.1}}};
  o.scan_timing = ScanTiming::kTrajectoryStamps;
  o.lidar = sim::DeviceModel::urg_04lx_ug01();
  SimulatedRobot robot(o);
  std::vector<RobotStep> scans;
  while (auto s = robot.next()) {
    if (s->kind == StepKind::kScan) scans.push_back(std::move(*s));
  }
  ASSERT_EQ(scans.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(scans[i].stamp, o.trajectory[i].stamp);
    EXPECT_EQ(scans[i].true_pose, o.trajectory[i].pose);
  }
  // Theta goes the short way round across +-pi: half way from -3.1 to 3.1 rad is -pi.
  const Pose2D mid = robot.true_pose_at(Time{12, 500'000'061});
  EXPECT_NEAR(std::abs(mid.theta), kPi, 1e-6);
  EXPECT_NEAR(mid.x, 1.1, 1e-9);
}

}  // namespace
}  // namespace sensornet::robot_sim

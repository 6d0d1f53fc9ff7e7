#include "sensornet/robot_node/carmen_input.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::robot_node {
namespace {

logs::ScanRecord scan_at(double t, Pose2D laser, Pose2D odom) {
  logs::ScanRecord s;
  s.timestamp = t;
  s.pose = laser;
  s.odom_pose = odom;
  return s;
}

logs::OdomRecord odom_at(double t, Pose2D pose, double tv = 0.0) {
  logs::OdomRecord o;
  o.timestamp = t;
  o.pose = pose;
  o.tv = tv;
  return o;
}

TEST(CarmenInput, InterpolatesOdometryAtEachScansTime) {
  logs::ScanLog log;
  log.odometry = {odom_at(10.0, {0, 0, 0}), odom_at(11.0, {1.0, 0.0, 0.2}),
                  odom_at(12.0, {1.0, 1.0, 0.4})};
  // The line's own odometry is stale (the last ODOM before it): not used when covered.
  log.scans = {scan_at(10.25, {}, {0, 0, 0}), scan_at(11.5, {}, {1.0, 0.0, 0.2}),
               scan_at(12.5, {3, 3, 0.5}, {3, 3, 0.5})};
  const CarmenInput in = prepare_carmen_input(log, {});
  ASSERT_EQ(in.odometry.size(), 3U);
  EXPECT_NEAR(in.odometry[0].x, 0.25, 1e-12);
  EXPECT_NEAR(in.odometry[0].theta, 0.05, 1e-12);
  EXPECT_NEAR(in.odometry[1].x, 1.0, 1e-12);
  EXPECT_NEAR(in.odometry[1].y, 0.5, 1e-12);
  EXPECT_NEAR(in.odometry[1].theta, 0.3, 1e-12);
  // Beyond the last ODOM: the scan line's odometry.
  EXPECT_EQ(in.odometry[2].x, 3.0);
  EXPECT_EQ(in.interpolated, 2U);
  EXPECT_EQ(in.from_scan_line, 1U);
}

TEST(CarmenInput, OdometryThatLosesTheDirectionOfTravelIsTurnedRound) {
  logs::ScanLog log;
  // Forward 1 m along x and stop; back up 0.5 m along an arc turning by 0.2 rad (tv < 0)
  // while the pose is integrated forward, as FR079's is; stop; forward 1 m again.
  const auto arc = [](double length, double turn) {
    return Pose2D{length * std::sin(turn) / turn, length * (1.0 - std::cos(turn)) / turn, turn};
  };
  const Pose2D stop{1.0, 0.0, 0.0};
  const Pose2D logged_half = geometry::compose(stop, arc(0.25, 0.1));
  const Pose2D logged_back = geometry::compose(logged_half, arc(0.25, 0.1));
  const Pose2D logged_end = geometry::compose(logged_back, Pose2D{1.0, 0.0, 0.0});
  log.odometry = {odom_at(0.0, {0, 0, 0}, 0.5),    odom_at(1.0, {0.5, 0, 0}, 0.5),
                  odom_at(2.0, stop, 0.5),         odom_at(3.0, stop, 0.0),
                  odom_at(4.0, logged_half, -0.5), odom_at(5.0, logged_back, -0.5),
                  odom_at(6.0, logged_back, 0.0),  odom_at(7.0, logged_end, 0.5)};
  log.scans = {scan_at(6.0, {}, {}), scan_at(7.0, {}, {}),
               scan_at(8.0, {}, geometry::compose(logged_end, Pose2D{0.1, 0.0, 0.0}))};
  const CarmenInput in = prepare_carmen_input(log, {});
  EXPECT_EQ(in.steps_agreeing, 3U);  // the steps without motion count neither way
  EXPECT_EQ(in.steps_contradicted, 2U);
  EXPECT_EQ(in.steps_reversed, 2U);
  const Pose2D a = arc(0.5, 0.2);
  const Pose2D back = geometry::compose(stop, Pose2D{-a.x, -a.y, a.theta});
  EXPECT_NEAR(in.odometry[0].x, back.x, 1e-12);
  EXPECT_NEAR(in.odometry[0].y, back.y, 1e-12);
  EXPECT_NEAR(in.odometry[0].theta, 0.2, 1e-12);
  EXPECT_LT(in.odometry[0].x, 0.55);  // behind where the forward motion stopped
  const Pose2D end = geometry::compose(back, Pose2D{1.0, 0.0, 0.0});
  EXPECT_NEAR(in.odometry[1].x, end.x, 1e-12);
  EXPECT_NEAR(in.odometry[1].y, end.y, 1e-12);
  // Beyond the last ODOM the scan line's odometry goes on from the turned-round chain.
  EXPECT_NEAR(in.odometry[2].x, end.x + 0.1 * std::cos(0.2), 1e-12);
  EXPECT_NEAR(in.odometry[2].y, end.y + 0.1 * std::sin(0.2), 1e-12);
}

TEST(CarmenInput, VelocitySignedTheOtherWayRoundLeavesTheOdometryAlone) {
  logs::ScanLog log;
  // Every step moves forward with tv < 0: that robot signs its velocity the other way
  // round, so the majority disagreeing is its convention, not an error.
  for (int i = 0; i < 4; ++i) log.odometry.push_back(odom_at(i, {0.5 * i, 0.0, 0.0}, -0.5));
  log.scans = {scan_at(2.5, {}, {})};
  const CarmenInput in = prepare_carmen_input(log, {});
  EXPECT_EQ(in.steps_contradicted, 3U);
  EXPECT_EQ(in.steps_reversed, 0U);
  EXPECT_NEAR(in.odometry[0].x, 1.25, 1e-12);
}

TEST(CarmenInput, NonFiniteOdometryIsLeftOutAndNamesItsLine) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  logs::ScanLog log;
  log.odometry = {odom_at(0.0, {0, 0, 0}, 0.5), odom_at(1.0, {nan, 0, 0}, 0.5),
                  odom_at(2.0, {1.0, 0, 0}, 0.5)};
  log.odometry[1].line = 7;
  log.scans = {scan_at(1.0, {}, {})};
  const CarmenInput in = prepare_carmen_input(log, {});
  EXPECT_EQ(in.odometry_lines_rejected, 1U);
  EXPECT_EQ(in.first_rejected_line, 7U);
  EXPECT_EQ(in.interpolated, 1U);
  EXPECT_NEAR(in.odometry[0].x, 0.5, 1e-12);  // between the two good lines around it

  // FLASER-only: a scan without usable odometry stands where the previous one was, and
  // the next good reading carries the motion made meanwhile.
  logs::ScanLog flaser;
  flaser.scans = {scan_at(0.0, {}, {0.2, 0.1, 0.0}), scan_at(0.1, {}, {nan, 0.1, 0.0}),
                  scan_at(0.2, {}, {0.4, 0.1, std::numeric_limits<double>::infinity()}),
                  scan_at(0.3, {}, {0.5, 0.1, 0.0})};
  flaser.scans[1].line = 12;
  const CarmenInput f = prepare_carmen_input(flaser, {});
  EXPECT_EQ(f.scan_odometry_rejected, 2U);
  EXPECT_EQ(f.first_rejected_line, 12U);
  for (const auto& p : f.odometry) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.theta));
  EXPECT_EQ(f.odometry[1].x, 0.2);
  EXPECT_EQ(f.odometry[2].x, 0.2);
  EXPECT_EQ(f.odometry[3].x, 0.5);
}

TEST(CarmenInput, OdometryStepsNoRobotCanMakeAreLeftOutAndNameTheirLine) {
  // ODOM at 10 Hz driving 0.5 m/s; lines 20-23 glitch to x = 10 km (0.4 s).
  logs::ScanLog log;
  for (int k = 0; k <= 50; ++k) {
    const double x = (k >= 20 && k < 24) ? 10000.0 : 0.05 * k;
    log.odometry.push_back(odom_at(0.1 * k, {x, 0, 0}, 0.5));
    log.odometry.back().line = static_cast<uint64_t>(k + 1);
  }
  log.scans = {scan_at(2.15, {}, {}), scan_at(4.0, {}, {})};
  const CarmenInput in = prepare_carmen_input(log, {});
  EXPECT_EQ(in.odometry_steps_rejected, 4U);
  EXPECT_EQ(in.odometry_lines_rejected, 0U);
  EXPECT_EQ(in.first_rejected_line, 21U);
  EXPECT_EQ(in.odometry_resets, 0U);
  ASSERT_EQ(in.odometry.size(), 2U);
  EXPECT_NEAR(in.odometry[0].x, 0.05 * 21.5, 1e-9);  // across the gap, on the drive
  EXPECT_NEAR(in.odometry[1].x, 2.0, 1e-9);

  // FLASER-only: a glitching line's odometry is the previous scan's.
  logs::ScanLog flaser;
  flaser.scans = {scan_at(0.0, {}, {0.2, 0.1, 0.0}), scan_at(0.1, {}, {5000.0, 0.1, 0.0}),
                  scan_at(0.2, {}, {0.3, 0.1, 0.0})};
  flaser.scans[1].line = 12;
  const CarmenInput f = prepare_carmen_input(flaser, {});
  EXPECT_EQ(f.odometry_steps_rejected, 1U);
  EXPECT_EQ(f.first_rejected_line, 12U);
  EXPECT_EQ(f.odometry[1].x, 0.2);
  EXPECT_EQ(f.odometry[2].x, 0.3);
}

TEST(CarmenInput, UnusableOdometryStampsFallBackToTheScanLines) {
  logs::ScanLog log;
  // Intel's ODOM stamps repeat and go back: interpolating them would invent motion.
  log.odometry = {odom_at(1.0, {0, 0, 0}), odom_at(1.0, {5, 0, 0}), odom_at(0.5, {7, 0, 0})};
  log.scans = {scan_at(0.9, {}, {0.1, 0.2, 0.3})};
  const CarmenInput in = prepare_carmen_input(log, {});
  EXPECT_EQ(in.from_scan_line, 1U);
  EXPECT_EQ(in.odometry[0].y, 0.2);
}

TEST(CarmenInput, MountingFromParamsThenPosesThenNone) {
  logs::ScanLog log;
  // FR079: the laser 4 cm behind the centre; the FLASER laser pose = odometry x mounting.
  const Pose2D mount{-0.04, 0.0, 0.0};
  for (int i = 0; i < 5; ++i) {
    const Pose2D odom{0.3 * i, -0.1 * i, 0.7 * i};
    log.scans.push_back(scan_at(i, geometry::compose(odom, mount), odom));
  }
  CarmenInput in = prepare_carmen_input(log, {});
  EXPECT_EQ(in.mounting_source, "FLASER poses");
  EXPECT_NEAR(in.mounting.x, -0.04, 1e-9);
  EXPECT_NEAR(in.mounting.y, 0.0, 1e-9);

  logs::ParamRecord forward{"robot_frontlaser_offset", "0.12", 0.0, 1};
  logs::ParamRecord side{"robot_frontlaser_side_offset", "-0.03", 0.0, 2};
  log.params = {forward, side};
  in = prepare_carmen_input(log, {});
  EXPECT_EQ(in.mounting_source, "PARAM");
  EXPECT_DOUBLE_EQ(in.mounting.x, 0.12);
  EXPECT_DOUBLE_EQ(in.mounting.y, -0.03);

  // A non-zero configured mounting wins over the log.
  in = prepare_carmen_input(log, {0.2, 0.0, 3.14159});
  EXPECT_EQ(in.mounting_source, "config");
  EXPECT_DOUBLE_EQ(in.mounting.theta, 3.14159);

  // Corrected logs: the laser triple is a reference pose, unrelated to odometry.
  log.params.clear();
  log.scans[3].pose = {5.0, 1.0, 0.0};
  in = prepare_carmen_input(log, {});
  EXPECT_EQ(in.mounting_source, "none");
  EXPECT_EQ(in.mounting.x, 0.0);
}

}  // namespace
}  // namespace sensornet::robot_node

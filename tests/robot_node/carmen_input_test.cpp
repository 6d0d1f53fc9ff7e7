#include "sensornet/robot_node/carmen_input.hpp"

#include <gtest/gtest.h>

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

logs::OdomRecord odom_at(double t, Pose2D pose) {
  logs::OdomRecord o;
  o.timestamp = t;
  o.pose = pose;
  return o;
}

TEST(CarmenInput, InterpolatesOdometryAtEachScansTime) {
  logs::ScanLog log;
  log.odometry = {odom_at(10.0, {0, 0, 0}), odom_at(11.0, {1.0, 0.0, 0.2}),
                  odom_at(12.0, {1.0, 1.0, 0.4})};
  // The line's own odometry is stale (the last ODOM before it): not used when covered.
  log.scans = {scan_at(10.25, {}, {0, 0, 0}), scan_at(11.5, {}, {1.0, 0.0, 0.2}),
               scan_at(12.5, {9, 9, 9}, {9, 9, 9})};
  const CarmenInput in = prepare_carmen_input(log, {});
  ASSERT_EQ(in.odometry.size(), 3U);
  EXPECT_NEAR(in.odometry[0].x, 0.25, 1e-12);
  EXPECT_NEAR(in.odometry[0].theta, 0.05, 1e-12);
  EXPECT_NEAR(in.odometry[1].x, 1.0, 1e-12);
  EXPECT_NEAR(in.odometry[1].y, 0.5, 1e-12);
  EXPECT_NEAR(in.odometry[1].theta, 0.3, 1e-12);
  // Beyond the last ODOM: the scan line's odometry.
  EXPECT_EQ(in.odometry[2].x, 9.0);
  EXPECT_EQ(in.interpolated, 2U);
  EXPECT_EQ(in.from_scan_line, 1U);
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

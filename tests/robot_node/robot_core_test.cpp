// RobotCore, the logic the live node and the run over recordings share: a scan waits until
// odometry covers its last beam, one that odometry can no longer place is dropped and
// counted, odometry of another robot is ignored, and the outputs come at the live rates of
// the caller's clock.

#include "sensornet/robot_node/robot_core.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sensornet::robot_node {
namespace {

RobotNodeOptions small_options() {
  RobotNodeOptions o;
  o.slam.particles = 2;
  o.slam.threads = 1;
  return o;
}

Odometry odom_at(double t, double x, const std::string& robot = "robot") {
  Odometry o;
  o.header.stamp = Time::from_seconds(t);
  o.robot_id = robot;
  o.pose.pose = {x, 0.0, 0.0};
  return o;
}

// Ten beams spread over 0.1 s (time_increment 0.01 s) at walls 2 m away.
LaserScan scan_at(double t) {
  LaserScan s;
  s.header.stamp = Time::from_seconds(t);
  s.sensor_id = "robot";
  s.angle_min = -0.5F;
  s.angle_increment = 0.1F;
  s.time_increment = 0.01F;
  s.range_min = 0.1F;
  s.range_max = 10.0F;
  s.ranges.assign(10, 2.0F);
  return s;
}

TEST(RobotCore, AScanWaitsForOdometryCoveringItsLastBeam) {
  RobotCore core(small_options(), "test", 0.0);
  core.on_odometry(odom_at(0.0, 0.0));
  core.on_scan(scan_at(0.0));
  core.on_odometry(odom_at(0.05, 0.01));
  core.tick(0.05, Time::from_seconds(0.05));
  EXPECT_EQ(core.slam().stats().scans, 0U);  // its last beam is at 0.1 s
  core.on_odometry(odom_at(0.1, 0.02));
  core.tick(0.1, Time::from_seconds(0.1));
  EXPECT_EQ(core.slam().stats().scans, 1U);
  EXPECT_EQ(core.scans_dropped(), 0U);
}

TEST(RobotCore, AScanOdometryCannotPlaceIsDroppedAndCounted) {
  RobotCore core(small_options(), "test", 0.0);
  core.on_odometry(odom_at(5.0, 0.0));
  core.on_odometry(odom_at(5.1, 0.01));
  core.on_scan(scan_at(1.0));  // before the odometry held
  core.tick(0.0, Time::from_seconds(5.1));
  EXPECT_EQ(core.slam().stats().scans, 0U);
  EXPECT_EQ(core.scans_dropped(), 1U);
}

TEST(RobotCore, OdometryOfAnotherRobotIsIgnored) {
  RobotCore core(small_options(), "test", 0.0);
  core.on_odometry(odom_at(0.0, 0.0, "other"));
  core.on_odometry(odom_at(0.2, 0.0, "other"));
  core.on_scan(scan_at(0.0));
  core.tick(0.2, Time::from_seconds(0.2));
  EXPECT_EQ(core.slam().stats().scans, 0U);  // still waiting for its own odometry
}

TEST(RobotCore, PublishesAtTheLiveRatesOfTheCallersClock) {
  RobotNodeOptions o = small_options();
  o.live.pose_rate_hz = 10.0;
  o.live.status_rate_hz = 2.0;
  RobotCore core(o, "test", 100.0);
  core.on_odometry(odom_at(0.0, 0.0));
  core.on_scan(scan_at(0.0));
  core.on_odometry(odom_at(0.2, 0.0));
  int poses = 0, paths = 0, maps = 0, statuses = 0;
  for (int k = 0; k <= 295; ++k) {  // 2.95 s of the caller's clock, which starts at 100 s
    const double now = 100.0 + 0.01 * k;
    const RobotOutputs out = core.tick(now, Time::from_seconds(now));
    poses += out.pose.has_value();
    paths += out.trajectory.has_value();
    maps += out.map.has_value();
    if (out.status) {
      ++statuses;
      EXPECT_EQ(out.status->vendor, "test");
      EXPECT_NEAR(out.status->uptime_s, now - 100.0, 1e-9);
      EXPECT_EQ(out.status->header.stamp, Time::from_seconds(now));
    }
  }
  EXPECT_NEAR(poses, 30, 1);
  EXPECT_EQ(statuses, 6);
  // One filter step: the path and the map once, not again until another step.
  EXPECT_EQ(paths, 1);
  EXPECT_EQ(maps, 1);
  EXPECT_EQ(core.maps_published(), 1U);
  const RobotOutputs last = core.finish(103.5, Time::from_seconds(103.5));
  EXPECT_TRUE(last.pose && last.trajectory && last.map && last.status);
  EXPECT_EQ(last.map->map_id, "robot");
  EXPECT_EQ(last.trajectory->poses.size(), 1U);
}

}  // namespace
}  // namespace sensornet::robot_node

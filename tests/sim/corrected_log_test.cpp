// sensornet-world --trajectory's writer: a raw log's scans at a trajectory's poses come
// back from the CARMEN reader as a corrected log (laser pose = robot pose x mounting,
// then the robot pose), scans without a pose are left out and counted, and a file that
// cannot be written is an error naming it.

#include "corrected_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::worlds {
namespace {

logs::ScanRecord scan_at(double t, float first_range) {
  logs::ScanRecord r;
  r.timestamp = t;
  r.logger_timestamp = t + 0.01;
  r.host = "robot";
  r.scan.ranges = {first_range, 2.5F, 3.25F, 81.83F};
  r.pose = {100.0, 100.0, 1.0};  // odometry: replaced
  r.odom_pose = r.pose;
  return r;
}

TEST(CorrectedLog, ScansComeBackAtTheTrajectorysPosesWithTheMountingApplied) {
  logs::ScanLog raw;
  raw.scans = {scan_at(10.0, 1.0F), scan_at(10.2, 1.5F), scan_at(10.4, 2.0F)};
  eval::Trajectory traj;
  traj.name = "trajectory.txt";
  traj.poses = {{10.4, -1.0, 2.0, -3.0}, {10.0002, 1.0, 2.0, 0.5}};  // any order; no 10.2
  const Pose2D mounting{-0.04, 0.01, 0.02};
  const auto out = std::filesystem::temp_directory_path() /
                   ("corrected-" + std::to_string(::getpid()) + ".log.gz");
  const CorrectedLogStats st = write_corrected_log(raw, traj, mounting, out);
  EXPECT_EQ(st.scans, 2U);
  EXPECT_EQ(st.without_pose, 1U);
  const logs::ScanLog back = logs::read_log(out);
  std::filesystem::remove(out);
  ASSERT_EQ(back.scans.size(), 2U);
  const Pose2D robots[] = {{1.0, 2.0, 0.5}, {-1.0, 2.0, geometry::wrap_angle(-3.0)}};
  const float firsts[] = {1.0F, 2.0F};
  for (std::size_t i = 0; i < 2; ++i) {
    const logs::ScanRecord& s = back.scans[i];
    const Pose2D laser = geometry::compose(robots[i], mounting);
    EXPECT_NEAR(s.pose.x, laser.x, 1e-6);
    EXPECT_NEAR(s.pose.y, laser.y, 1e-6);
    EXPECT_NEAR(geometry::wrap_angle(s.pose.theta - laser.theta), 0.0, 1e-6);
    EXPECT_NEAR(s.odom_pose.x, robots[i].x, 1e-6);
    EXPECT_NEAR(geometry::wrap_angle(s.odom_pose.theta - robots[i].theta), 0.0, 1e-6);
    ASSERT_EQ(s.scan.ranges.size(), 4U);
    EXPECT_FLOAT_EQ(s.scan.ranges[0], firsts[i]);
    EXPECT_FLOAT_EQ(s.scan.ranges[2], 3.25F);
    EXPECT_NEAR(s.timestamp, i == 0 ? 10.0 : 10.4, 1e-6);
  }
}

TEST(CorrectedLog, NoPoseAtAllOrAnUnwritableFileIsAnErrorNamingIt) {
  logs::ScanLog raw;
  raw.scans = {scan_at(10.0, 1.0F)};
  eval::Trajectory far;
  far.name = "far.txt";
  far.poses = {{20.0, 0.0, 0.0, 0.0}};
  const auto out = std::filesystem::temp_directory_path() /
                   ("corrected-none-" + std::to_string(::getpid()) + ".log");
  try {
    write_corrected_log(raw, far, {}, out);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("far.txt"), std::string::npos) << e.what();
  }
  // Written whole or not at all: a log with no scan is not left behind.
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(out);
  try {
    write_corrected_log(raw, far, {}, "/nonexistent-dir/x.log.gz");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.log.gz"), std::string::npos);
  }
}

}  // namespace
}  // namespace sensornet::worlds

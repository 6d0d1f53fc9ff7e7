// The reference-trajectory mode on a real corrected log (Intel): the robot is exactly at
// the log's poses at the log's timestamps, and its scans there see the world.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::robot_sim {
namespace {

const std::string kIntel = SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz";
const std::string kOrebro = SENSORNET_DATA_DIR "/carmen/orebro-corrected.log.gz";

TEST(CarmenTrajectory, HoldsEveryFlaserPoseAndTimestamp) {
  CarmenTrajectoryStats stats;
  const auto trajectory = load_carmen_trajectory(kIntel, {}, &stats);
  const logs::ScanLog log = logs::read_log(kIntel);
  ASSERT_EQ(log.scans.size(), 910U);
  // Intel's corrected log has 4 FLASER lines stamped before the line above them (the
  // first is scan 295: 940.54 s after 940.654 s); they are skipped by default.
  EXPECT_EQ(stats.flaser, 910U);
  EXPECT_EQ(stats.skipped, 4U);
  EXPECT_EQ(stats.first_unordered, 295U);
  ASSERT_EQ(trajectory.size(), 906U);
  std::size_t k = 0;
  for (const auto& scan : log.scans) {
    const Time stamp = Time::from_seconds(scan.timestamp);
    if (k > 0 && stamp <= trajectory[k - 1].stamp) continue;  // a skipped one
    ASSERT_LT(k, trajectory.size());
    EXPECT_EQ(trajectory[k].pose, scan.pose) << k;
    EXPECT_EQ(trajectory[k].stamp, stamp) << k;
    ++k;
  }
  EXPECT_EQ(k, 906U);
  EXPECT_EQ(trajectory.front().pose, (Pose2D{0.600266, -0.0320327, -0.354665}));
  EXPECT_NEAR(trajectory.front().stamp.seconds(), 32.9068, 1e-6);
  try {
    (void)load_carmen_trajectory(kIntel, {.unordered = UnorderedStamps::kError});
    ADD_FAILURE() << "kError on Intel's unordered lines";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("(scan 295)"), std::string::npos) << e.what();
  }
}

TEST(CarmenTrajectory, AllEqualTimestampsNeedStampingByIndex) {
  try {
    (void)load_carmen_trajectory(kOrebro);
    ADD_FAILURE() << "Orebro's timestamps are all 0";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("orebro-corrected.log.gz"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("by index"), std::string::npos) << e.what();
  }
  CarmenTrajectoryStats stats;
  const auto trajectory = load_carmen_trajectory(
      kOrebro, {.unordered = UnorderedStamps::kByIndex, .index_period = 0.5}, &stats);
  ASSERT_EQ(trajectory.size(), 237U);
  EXPECT_TRUE(stats.restamped);
  EXPECT_EQ(trajectory[10].stamp, (Time{5, 0}));
  EXPECT_THROW((void)load_carmen_trajectory("/nonexistent.log"), std::runtime_error);
}

TEST(CarmenTrajectory, RobotIsAtTheLogsPosesAtTheLogsTimestampsExactly) {
  SimRobotOptions o;
  o.trajectory = load_carmen_trajectory(kIntel);
  o.scan_every = 0;
  o.noise = OdometryNoise::none();
  SimulatedRobot robot(o);
  EXPECT_EQ(robot.start_time(), o.trajectory.front().stamp);
  EXPECT_EQ(robot.end_time(), o.trajectory.back().stamp);
  for (const auto& p : o.trajectory) ASSERT_EQ(robot.true_pose_at(p.stamp), p.pose);
  // Noise-free odometry follows the whole 44 minutes (~130,000 increments) within 1e-9,
  // sideways interpolation between the log's poses included.
  std::size_t n = 0;
  double worst = 0.0;
  while (auto s = robot.next()) {
    const Pose2D& q = s->odom.pose.pose;
    worst = std::max({worst, std::abs(q.x - s->true_pose.x), std::abs(q.y - s->true_pose.y),
                      std::abs(normalize_angle(q.theta - s->true_pose.theta))});
    ++n;
  }
  EXPECT_LE(worst, 1e-9);
  EXPECT_GT(n, 130'000U);
}

TEST(CarmenTrajectory, ScansAtTheLogsStampsAreTakenAtTheLogsPoses) {
  auto world = worlds::world_from_carmen(kIntel);
  SimRobotOptions o;
  o.world = world;
  o.trajectory = load_carmen_trajectory(kIntel);
  o.scan_timing = ScanTiming::kTrajectoryStamps;
  o.lidar = sim::DeviceModel::urg_04lx_ug01();
  o.odom_rate_hz = 0.0;  // one odometry per scan
  SimulatedRobot robot(o);
  std::size_t k = 0;
  std::size_t returns = 0;
  std::size_t beams = 0;
  while (auto s = robot.next()) {
    if (s->kind != StepKind::kScan) continue;
    ASSERT_LT(k, o.trajectory.size());
    EXPECT_EQ(s->stamp, o.trajectory[k].stamp);
    EXPECT_EQ(s->true_pose, o.trajectory[k].pose);
    for (float r : s->scan.ranges) {
      returns += std::isfinite(r) ? 1U : 0U;
      ++beams;
    }
    ++k;
  }
  EXPECT_EQ(k, 906U);
  EXPECT_EQ(robot.odometry_count(), 906U);
  // Indoors within 5.6 m, most beams of the URG see a wall.
  EXPECT_GT(static_cast<double>(returns) / static_cast<double>(beams), 0.8);
}

}  // namespace
}  // namespace sensornet::robot_sim

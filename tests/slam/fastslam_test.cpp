// FastSLAM end to end: on the real Intel lab log (noisy odometry, reference poses
// beside it), and in simulation with exact ground truth.

#include "sensornet/slam/fastslam.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "map_agreement.hpp"
#include "sensornet/eval/metrics.hpp"
#include "sensornet/eval/trajectory.hpp"
#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::slam {
namespace {

std::vector<eval::StampedPose> stamped(const std::vector<TimedPose2D>& poses) {
  std::vector<eval::StampedPose> out;
  for (const auto& p : poses) out.push_back({p.stamp.seconds(), p.pose.x, p.pose.y, p.pose.theta});
  return out;
}

// The whole Intel log, 30 particles, as robot_node runs it. Measured here: ATE RMSE
// 0.082 m with seed 1 (0.08-0.16 m over seeds 1-3); raw odometry 9.5 m. The bound
// leaves room for the spread over platforms, and is far below odometry.
TEST(FastSlam, IntelLabAteFarBelowOdometry) {
  logs::ReaderOptions ro;
  ro.read_odometry = false;
  logs::CarmenReader reader(SENSORNET_DATA_DIR "/carmen/intel-noisy.log.gz", ro);
  FastSlamOptions options;
  options.seed = 1;
  FastSlam slam(options);
  std::vector<TimedPose2D> odometry;
  while (auto rec = reader.next_scan()) {
    slam.add_scan(rec->scan, rec->odom_pose);
    odometry.push_back({rec->scan.header.stamp, rec->odom_pose});
  }
  const auto ref = eval::read_trajectory(SENSORNET_DATA_DIR "/carmen/intel-noisy.ref.txt");
  const auto est = slam.trajectory();
  ASSERT_EQ(est.size(), ref.poses.size());
  const auto ate = eval::compute_ate(stamped(est), ref.poses);
  const auto odo = eval::compute_ate(stamped(odometry), ref.poses);
  std::printf("ATE RMSE %.3f m (odometry %.3f m), %llu resamplings, %llu match failures\n",
              ate.rmse, odo.rmse, static_cast<unsigned long long>(slam.stats().resamplings),
              static_cast<unsigned long long>(slam.stats().match_failures));
  EXPECT_LT(ate.rmse, 0.25);
  EXPECT_GT(odo.rmse, 5.0);
}

// The same seed gives the same path, whatever the number of threads.
TEST(FastSlam, SameSeedSameResultOnOneThreadOrTwo) {
  auto run = [](unsigned threads) {
    logs::ReaderOptions ro;
    ro.read_odometry = false;
    logs::CarmenReader reader(SENSORNET_DATA_DIR "/carmen/intel-noisy.log.gz", ro);
    FastSlamOptions options;
    options.threads = threads;
    options.particles = 10;
    FastSlam slam(options);
    for (int i = 0; i < 150; ++i) {
      auto rec = reader.next_scan();
      slam.add_scan(rec->scan, rec->odom_pose);
    }
    return slam.trajectory();
  };
  EXPECT_EQ(run(1), run(2));
}

// Simulation: a UTM-30LX robot on the first part of the Intel reference path, noisy
// odometry; SLAM against the exact true path and the world map.
TEST(FastSlam, SimulatedRobotTracksTheTruePathAndMapsTheWorld) {
  const OccupancyGrid world_grid =
      worlds::map_carmen_log(SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz");
  auto world = std::make_shared<sim::World>(world_grid);
  // Waypoints along the first part of the log's path (about a quarter of the
  // building), driven like a differential drive: turn on the spot, then straight.
  auto path =
      robot_sim::load_carmen_trajectory(SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz");
  path.resize(120);
  robot_sim::SimRobotOptions ro;
  ro.world = world;
  for (const auto& p : path) ro.waypoints.push_back({p.pose.x, p.pose.y});
  ro.scan_every = 8;      // 5 Hz
  ro.odom_rate_hz = 0.0;  // one odometry pose per scan
  ro.seed = 4;
  if (std::getenv("ZERO_NOISE")) ro.noise = {0, 0, 0, 0, 0, 0};
  robot_sim::SimulatedRobot robot(ro);
  FastSlamOptions options;
  options.particles = 20;
  FastSlam slam(options);
  Pose2D odom;
  std::vector<TimedPose2D> truth;
  while (auto step = robot.next()) {
    if (step->kind == robot_sim::StepKind::kOdometry) {
      odom = step->odom.pose.pose;
    } else {
      slam.add_scan(step->scan, odom);
      truth.push_back({step->stamp, step->true_pose});
    }
  }
  ASSERT_GT(truth.size(), 100U);
  const auto ate = eval::compute_ate(stamped(slam.trajectory()), stamped(truth));
  std::printf("simulation: %zu scans, ATE RMSE %.3f m, max %.3f m\n", truth.size(), ate.rmse,
              ate.max);
  EXPECT_LT(ate.rmse, 0.10);
  // The map, in the world frame (the filter starts at the true start pose).
  const auto agreement = testing::map_agreement(slam.map(), Pose2D{}, world_grid);
  std::printf("map agreement %.4f over %zu cells, occupied %.4f\n", agreement.fraction(),
              agreement.compared, agreement.occupied_fraction());
  EXPECT_GT(agreement.compared, 20000U);
  EXPECT_GE(agreement.fraction(), 0.95);
}

}  // namespace
}  // namespace sensornet::slam

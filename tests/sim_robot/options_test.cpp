// sensornet-sim-robot's YAML: the shipped config, defaults, and errors that name the key.

#include <gtest/gtest.h>

#include <string>

#include "sensornet/config/config_node.hpp"
#include "sensornet/sim_robot/sim_robot_node.hpp"
#include "sensornet/sim_robot/sim_robot_options.hpp"

namespace sensornet::sim_robot {
namespace {

using robot_sim::OdometryNoise;
using robot_sim::ScanTiming;
using robot_sim::UnorderedStamps;

SimRobotNodeOptions parse(const std::string& yaml) {
  return parse_sim_robot_options(yaml, "test.yaml", "/base");
}

void expect_error(const std::string& yaml, const std::string& key) {
  try {
    (void)parse(yaml);
    ADD_FAILURE() << "no error for " << key;
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml: " + key), std::string::npos) << e.what();
  }
}

const std::string kMinimal = "world: {carmen: w.log}\npath: {waypoints: [[0, 0], [1, 0]]}\n";

TEST(SimRobotNodeOptions, TheShippedConfigLoadsWithItsDocumentedDefaults) {
  const auto o = load_sim_robot_options(SENSORNET_CONFIG_DIR "/sim-robot.yaml");
  const SimRobotNodeOptions d;
  EXPECT_EQ(o.robot_id, "robot");
  EXPECT_EQ(o.world_carmen.filename(), "intel-corrected.log.gz");
  EXPECT_TRUE(std::filesystem::exists(o.world_carmen)) << o.world_carmen;
  EXPECT_EQ(o.trajectory_log, o.world_carmen);  // trajectory: carmen
  EXPECT_TRUE(o.waypoints.empty());
  EXPECT_EQ(o.world_resolution, d.world_resolution);
  EXPECT_EQ(o.speed, d.speed);
  EXPECT_EQ(o.max_angular_rate, d.max_angular_rate);
  EXPECT_FALSE(o.initial_heading.has_value());
  EXPECT_EQ(o.scan_timing, ScanTiming::kPeriodic);
  EXPECT_EQ(o.trajectory.unordered, UnorderedStamps::kSkip);
  EXPECT_EQ(o.lidar_model, "utm30lx");
  EXPECT_EQ(o.sensor_id, "");
  EXPECT_EQ(o.mounting, Pose2D{});
  EXPECT_EQ(o.scan_every, 1U);
  EXPECT_FALSE(o.distortion);
  EXPECT_TRUE(o.lidar_noise);
  EXPECT_EQ(o.odom_rate_hz, 50.0);
  const OdometryNoise n;
  EXPECT_EQ(o.noise.alpha1, n.alpha1);
  EXPECT_EQ(o.noise.alpha2, n.alpha2);
  EXPECT_EQ(o.noise.alpha3, n.alpha3);
  EXPECT_EQ(o.noise.alpha4, n.alpha4);
  EXPECT_EQ(o.noise.scale_error, 0.0);
  EXPECT_EQ(o.noise.heading_drift, 0.0);
  EXPECT_EQ(o.seed, 1U);
  EXPECT_TRUE(o.realtime);
  EXPECT_EQ(o.realtime_factor, 1.0);
  EXPECT_TRUE(o.wall_stamps);
  EXPECT_EQ(o.wait_for_reader, d.wait_for_reader);
  EXPECT_EQ(o.status_rate_hz, 1.0);
  EXPECT_EQ(o.dds.vendor, "");
  EXPECT_EQ(o.dds.domain, 0U);
  EXPECT_TRUE(o.dds.loopback);
}

TEST(SimRobotNodeOptions, WaypointsAndRelativePaths) {
  const auto o = parse(
      "robot_id: r2\n"
      "world: {carmen: ../logs/w.log.gz, resolution: 0.1}\n"
      "path: {waypoints: [[0.5, 1], [2, 3.5], [4, 4]], speed: 0.8, initial_heading: 1.5}\n"
      "lidar: {model: urg04lx, mounting: [0.1, 0, 0.05], distortion: true, scan_every: 2}\n"
      "odometry: {rate_hz: 0, noise: {alpha2: 0.5, scale_error: 0.02}}\n"
      "stamps: path\n");
  EXPECT_EQ(o.world_carmen, std::filesystem::path("/logs/w.log.gz"));
  ASSERT_EQ(o.waypoints.size(), 3U);
  EXPECT_EQ(o.waypoints[1], (Point2D{2, 3.5}));
  EXPECT_EQ(o.speed, 0.8);
  EXPECT_EQ(o.initial_heading, 1.5);
  EXPECT_EQ(o.lidar_model, "urg04lx");
  EXPECT_EQ(o.mounting, (Pose2D{0.1, 0, 0.05}));
  EXPECT_TRUE(o.distortion);
  EXPECT_EQ(o.scan_every, 2U);
  EXPECT_EQ(o.odom_rate_hz, 0.0);
  EXPECT_EQ(o.noise.alpha2, 0.5);
  EXPECT_EQ(o.noise.scale_error, 0.02);
  EXPECT_FALSE(o.wall_stamps);

  // The library options built from them.
  const auto r = robot_options(o, nullptr, Time{100, 0});
  EXPECT_EQ(r.lidar.name, "URG-04LX-UG01");
  EXPECT_EQ(r.sensor_id, "r2");
  EXPECT_EQ(r.robot_id, "r2");
  EXPECT_EQ(r.start_time, Time{});  // stamps: path
  EXPECT_EQ(r.waypoints.size(), 3U);
  auto wall = o;
  wall.wall_stamps = true;
  EXPECT_EQ(robot_options(wall, nullptr, Time{100, 0}).start_time, (Time{100, 0}));
}

TEST(SimRobotNodeOptions, WallStampsShiftTheTrajectoryToNow) {
  auto o = parse("world: {carmen: " SENSORNET_DATA_DIR
                 "/carmen/intel-corrected.log.gz}\npath: {trajectory: carmen}\n");
  const auto r = robot_options(o, nullptr, Time{1000, 0});
  ASSERT_EQ(r.trajectory.size(), 906U);
  EXPECT_EQ(r.trajectory.front().stamp, (Time{1000, 0}));
  const double span = r.trajectory.back().stamp.seconds() - r.trajectory.front().stamp.seconds();
  EXPECT_NEAR(span, 2683.77 - 32.9068, 1e-3);
  o.wall_stamps = false;
  EXPECT_NEAR(robot_options(o, nullptr, Time{1000, 0}).trajectory.front().stamp.seconds(), 32.9068,
              1e-6);
}

TEST(SimRobotNodeOptions, ErrorsNameTheKey) {
  expect_error(kMinimal + "speed: 1\n", "unknown key speed");
  expect_error(kMinimal + "lidar: {modle: utm30lx}\n", "unknown key lidar.modle");
  expect_error("world: {yaml: map.yaml}\npath: {waypoints: [[0, 0], [1, 0]]}\n", "world.yaml");
  expect_error("path: {waypoints: [[0, 0], [1, 0]]}\n", "world.carmen");
  expect_error("world: {carmen: w.log}\n", "path.trajectory");
  expect_error("world: {carmen: w.log}\npath: {trajectory: carmen, waypoints: [[0, 0], [1, 0]]}\n",
               "path.trajectory");
  expect_error("world: {carmen: w.log}\npath: {waypoints: [[0, 0, 1], [1, 0]]}\n",
               "path.waypoints");
  expect_error("world: {carmen: w.log}\npath: {waypoints: [[0, 0]]}\n", "path.waypoints");
  expect_error(kMinimal + "lidar: {model: lms200}\n", "lidar.model");
  expect_error(kMinimal + "lidar: {mounting: [0, 0]}\n", "lidar.mounting");
  expect_error(kMinimal + "odometry: {noise: {alpha1: -1}}\n", "odometry.noise.alpha1");
  expect_error(kMinimal + "odometry: {rate_hz: 0}\nlidar: {scan_every: 0}\n", "odometry.rate_hz");
  expect_error(kMinimal + "realtime_factor: 0\n", "realtime_factor");
  expect_error(kMinimal + "stamps: gps\n", "stamps");
  expect_error(kMinimal + "dds: {domain: 300}\n", "dds.domain");
  expect_error(
      "world: {carmen: w.log}\npath: {waypoints: [[0, 0], [1, 0]], scan_timing: trajectory}\n",
      "path.scan_timing");
}

}  // namespace
}  // namespace sensornet::sim_robot

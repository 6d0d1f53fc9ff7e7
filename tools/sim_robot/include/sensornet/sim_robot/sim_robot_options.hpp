#pragma once
// Everything sensornet-sim-robot is configured with, read once from YAML at start-up
// (deploy/config/sim-robot.yaml documents every key and its default).

#include <cstdint>
#include <filesystem>

#include <optional>
#include <string>
#include <vector>
#include "sensornet/config/dds_section.hpp"

#include "sensornet/robot_sim/simulated_robot.hpp"

namespace sensornet::sim_robot {

using SimRobotDdsOptions = config::DdsSection;

struct SimRobotNodeOptions {
  std::string robot_id = "robot";
  std::string log_level = "info";

  std::filesystem::path world_carmen;  // a corrected CARMEN log mapped at its poses
  double world_resolution = 0.05;

  // Path: a CARMEN log's reference trajectory, or waypoints.
  std::filesystem::path trajectory_log;  // empty: waypoints
  std::vector<Point2D> waypoints;
  double speed = 0.5;
  double max_angular_rate = 1.0;
  std::optional<double> initial_heading;
  robot_sim::ScanTiming scan_timing = robot_sim::ScanTiming::kPeriodic;
  robot_sim::CarmenTrajectoryOptions
      trajectory;  // logs with unordered stamps (see simulated_robot.hpp)

  std::string lidar_model = "utm30lx";  // utm30lx | urg04lx
  std::string sensor_id;                // "" = robot_id
  Pose2D mounting;
  uint32_t scan_every = 1;
  bool distortion = false;
  bool lidar_noise = true;

  double odom_rate_hz = 50.0;
  robot_sim::OdometryNoise noise;
  uint64_t seed = 1;

  bool realtime = true;
  double realtime_factor = 1.0;
  bool wall_stamps = true;        // stamps: wall (shifted to start now) | path
  double wait_for_reader = 10.0;  // s; 0 = do not wait
  int32_t wait_for_readers = 1;   // readers of scan and odometry each (a recorder is one more)
  double status_rate_hz = 1.0;
  double progress_interval = 5.0;  // s between progress lines; 0 = none

  SimRobotDdsOptions dds;
};

// Reads and validates a config file; relative paths are taken from the file's
// directory. Throws config::ConfigError naming the file and the key.
SimRobotNodeOptions load_sim_robot_options(const std::filesystem::path& file);
SimRobotNodeOptions parse_sim_robot_options(const std::string& yaml, const std::string& source_name,
                                            const std::filesystem::path& base_dir);

}  // namespace sensornet::sim_robot

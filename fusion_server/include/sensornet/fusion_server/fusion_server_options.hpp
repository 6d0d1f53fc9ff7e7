#pragma once
// fusion_server's configuration, read once from YAML (deploy/config/fusion.yaml documents
// every key and its default).

#include <filesystem>
#include <map>
#include <string>

#include "sensornet/config/dds_section.hpp"
#include "sensornet/fusion/fusion_core.hpp"
#include "sensornet/fusion/map_joining.hpp"
#include "sensornet/validation/input_bounds.hpp"

namespace sensornet::fusion_server {

struct ServerOptions {
  std::string robot_id = "robot";    // whose map (OccupancyGrid.map_id) to register against
  std::filesystem::path state_dir;   // persisted state; "" = none
  std::filesystem::path output_dir;  // global.pgm/.yaml/.png written here; "" = none
  double step_rate_hz = 2.0;         // registrations are considered this often
  double global_map_rate_hz = 1.0;   // at most (<= 1)
  double status_rate_hz = 1.0;
  double save_period_s = 10.0;            // state and map files at most this often (and at exit)
  std::map<std::string, Pose2D> guesses;  // sensor id -> initial guess (world_T_sensor)
  // A sensor's (or the robot's) publishing participant silent this long may be replaced by
  // another under its id (a restart); before that, a second one is a contradiction.
  double publisher_timeout_s = 5.0;
  config::DdsSection dds;
};

struct FusionServerOptions {
  std::string log_level = "info";
  fusion::FusionOptions fusion;
  // fusion.joining: the robot's pose graph and submaps with the locked sensors in them.
  fusion::MapJoiningOptions joining;
  ServerOptions server;
  validation::InputBounds input;  // what peers may send (input: section)
};

// Throws config::ConfigError naming the file and the key.
FusionServerOptions load_fusion_server_options(const std::filesystem::path& file);
FusionServerOptions parse_fusion_server_options(const std::string& yaml,
                                                const std::string& source_name);

}  // namespace sensornet::fusion_server

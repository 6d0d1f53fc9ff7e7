#pragma once
// Everything a sensor_node is configured with, read once from YAML at start-up
// (deploy/config/sensor-*.yaml documents every key and its default).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/config/dds_section.hpp"
#include "sensornet/messages/common.hpp"
#include "sensornet/validation/input_bounds.hpp"

namespace sensornet::sensor_node {

using DdsOptions = config::DdsSection;

struct WalkerOptions {
  double radius = 0.2;  // m
  double speed = 1.0;   // m/s
  std::vector<Point2D> path;
};

struct SimSourceOptions {
  std::filesystem::path world_carmen;  // a corrected CARMEN log mapped at its poses ...
  std::filesystem::path world_yaml;    // ... or a map_server YAML
  double world_resolution = 0.05;
  std::string model = "urg04lx";
  Pose2D pose;  // true pose of the sensor in the world
  uint64_t seed = 1;
  bool realtime = true;
  uint64_t max_scans = 0;      // 0: unlimited
  uint32_t scan_interval = 0;  // revolutions skipped between scans (SCIP MD's digit, 0..9)
  std::vector<WalkerOptions> walkers;
};

struct HokuyoSourceOptions {
  std::string device = "/dev/ttyACM0";
  int baud = 115200;
  bool continuous = true;
};

struct CarmenSourceOptions {
  std::filesystem::path file;
  double rate = 1.0;  // 0: as fast as possible
};

struct SourceOptions {
  enum class Kind { kSim, kHokuyo, kCarmen };
  Kind kind = Kind::kSim;
  SimSourceOptions sim;
  HokuyoSourceOptions hokuyo;
  CarmenSourceOptions carmen;
};

struct MapOptions {
  double resolution = 0.05;
  double size = 12.0;
  double range_cutoff = 5.0;
  double no_return_clear = 5.0;
};

struct PublishOptions {
  double map_rate_hz = 1.0;
  double map_change_fraction = 0.005;
  double status_rate_hz = 1.0;
};

struct MotionOptions {
  bool enabled = true;
  uint32_t warmup_scans = 20;
  double free_probability = 0.2;
  uint32_t min_points = 3;
};

struct SensorNodeOptions {
  std::string node_id;
  std::string log_level = "info";
  DdsOptions dds;
  SourceOptions source;
  Pose2D mounting;
  std::optional<Pose2D> initial_guess;
  MapOptions map;
  PublishOptions publish;
  MotionOptions motion;
  validation::InputBounds input;  // what the device's scans may be (input: section)
};

// Reads and validates a config file; relative paths are taken from the file's
// directory. Throws config::ConfigError naming the file and the key.
SensorNodeOptions load_sensor_node_options(const std::filesystem::path& file);
SensorNodeOptions parse_sensor_node_options(const std::string& yaml, const std::string& source_name,
                                            const std::filesystem::path& base_dir);

}  // namespace sensornet::sensor_node

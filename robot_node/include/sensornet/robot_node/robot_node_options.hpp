#pragma once
// robot_node's configuration, read once from YAML (deploy/config/robot.yaml documents
// every key and its default).

#include <filesystem>
#include <string>
#include <vector>

#include "sensornet/backend/submap_backend.hpp"
#include "sensornet/config/dds_section.hpp"
#include "sensornet/slam/fastslam.hpp"
#include "sensornet/validation/input_bounds.hpp"

namespace sensornet::robot_node {

struct LiveOptions {
  std::string robot_id = "robot";
  config::DdsSection dds;
  // At most, per second of the scans' stamps (the map and the path: a replay at any pace
  // publishes the maps a live run would); the pose and the status per second of the node's
  // clock.
  double map_rate_hz = 1.0;
  double pose_rate_hz = 10.0;
  double trajectory_rate_hz = 1.0;
  double status_rate_hz = 1.0;
};

// The back end behind FastSLAM (robot_node/backend): submaps, pose graph, loop closure.
// What the back end builds its chain of scans from (it matches each scan against its
// submaps itself). Measured on the benchmark's raw logs (docs/benchmarks.md): the wheel
// odometry gives the better graph; the best particle's path jumps where resampling
// switches to another hypothesis, and those jumps become rigid links the loop closures
// cannot undo (FR079: 0.05 m against 0.93 m).
enum class BackendInput { kOdometry, kFrontEnd };

struct BackendSection {
  // On by default: on every log it is better than the front end alone (docs/benchmarks.md):
  // the benchmark's raw logs (FR079 0.031 against 0.550 m, Intel 0.023 against 0.163 m),
  // the three noisy logs with the local search (0.078 / 0.051 / 0.199 against 0.082 /
  // 0.066 / 0.257 m ATE) and, for the sensors registered on its maps, the generated
  // scenarios (71 % of the locked within 50 mm / 1 deg against 47 %). The live demo keeps
  // FastSLAM for now (deploy/lib/topology.sh: its replays must reproduce it).
  // `robot_node --backend off` or backend.enabled: false gives FastSLAM's best particle.
  bool enabled = true;
  BackendInput input = BackendInput::kOdometry;
  // With input kOdometry the particle filter feeds nothing into the answer: it runs only
  // when asked (frontend_trajectory.txt, for comparison); on the raw logs it costs 12-13 s
  // of CPU.
  bool run_front_end = false;
  backend::BackendOptions options;
};

// What the live node publishes for map joining with the back end on (robot/graph,
// robot/submap).
struct PublishOptions {
  // The pose graph after an applied optimisation (or a newly finished submap) at most once
  // per this many seconds of the scans' stamps, like the map: a solve re-sends the whole graph.
  double graph_period = 2.0;
};

struct RobotNodeOptions {
  std::string log_level = "info";
  slam::FastSlamOptions slam;
  BackendSection backend;
  LiveOptions live;
  PublishOptions publish;
  validation::InputBounds input;  // what peers and recordings may send (input: section)
};

// Throws config::ConfigError naming the file and the key.
RobotNodeOptions load_robot_node_options(const std::filesystem::path& file);
RobotNodeOptions parse_robot_node_options(const std::string& yaml, const std::string& source_name);

}  // namespace sensornet::robot_node

#pragma once
// A scenario: one world, one simulated robot driving through it, and the fixed sensors
// whose poses the system must find. Read from YAML (deploy/scenarios/*.yaml document every
// key); sensornet-scenario runs one in a single process.
//
//   world: {carmen: PATH-to-corrected-log.gz, resolution: 0.05}  # or {yaml: map.yaml}
//          (either with mirror: true for the world beside its mirror image)
//   robot: {trajectory: carmen, lidar: utm30lx, seed: 1}         # or {waypoints: [[x, y], ...]}
//   sensors:
//     - {id: s0, pose: [x, y, theta], model: urg04lx}            # true pose, theta in rad
//     - {id: s1, pose: [x, y, theta], model: urg04lx, guess: [x, y, theta]}
//   run: {sensor_scan_period_s: 0.5}                             # optional runner knobs
//
//   const auto spec = scenario::load_scenario("deploy/scenarios/rooms-loop.yaml");
//   const auto world = scenario::build_world(spec);
//   scenario::validate_scenario(spec, *world);  // sensors and waypoints against the walls
//
// Paths in the file are taken relative to the file's directory. Errors are
// config::ConfigError: parse errors name the file and the key ("rooms-loop.yaml:
// sensors[2].model: ..."), sensor errors also name the sensor id.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/config/config_node.hpp"
#include "sensornet/messages/common.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/sim/device_model.hpp"
#include "sensornet/sim/world.hpp"

namespace sensornet::scenario {

struct WorldSpec {
  enum class Kind { kCarmen, kMapFile };
  Kind kind = Kind::kCarmen;
  // kCarmen: a corrected CARMEN log mapped at its reference poses (worlds::map_carmen_log).
  std::filesystem::path carmen;
  double resolution = 0.05;  // m per cell (0.01..1)
  // kMapFile: a ROS map_server map. `yaml` names its image itself; `image` is optional in
  // the file and, when given, must be that same image (a check, not an override).
  std::filesystem::path yaml;
  std::filesystem::path image;
  // The world beside its own mirror image (reflected across its right edge): a building
  // whose two wings repeat each other, the layout that makes look-alike places. The
  // original keeps its coordinates, so a log's path still runs through it.
  bool mirror = false;
};

struct RobotSpec {
  // The path: exactly one of the two. "trajectory: carmen" is the world's own log (the
  // reference trajectory the log was recorded on); a path names another corrected log.
  std::filesystem::path trajectory;  // empty: waypoints
  std::vector<Point2D> waypoints;    // at least two; turn on the spot, drive straight
  // Trajectory logs whose FLASER stamps do not increase: `unordered_stamps: skip` (default)
  // drops the poses out of order, `by_index` keeps every pose in file order (Örebro's
  // corrected log: every stamp repeats). The path is driven in order either way.
  bool stamps_by_index = false;
  double speed = 0.5;                     // m/s along waypoint legs
  double max_angular_rate = 1.0;          // rad/s turning on the spot
  std::optional<double> initial_heading;  // rad; default: facing waypoints[1]
  std::string lidar = "utm30lx";          // a model name, see device_model()
  uint64_t seed = 1;                      // lidar and odometry noise
  // Defaults: robot_sim::OdometryNoise's; the file may override any field.
  robot_sim::OdometryNoise odometry_noise;
};

struct SensorSpec {
  std::string id;
  Pose2D pose;  // true pose, world frame (theta in rad)
  std::string model = "urg04lx";
  std::optional<Pose2D> guess;  // initial guess handed to the system; none: it must search
};

// Knobs for the runner, with the defaults it uses when `run:` leaves them out.
struct RunSpec {
  // Each fixed sensor scans once every this many seconds of simulated time (a real
  // URG-04LX scans every 0.1 s). Static sensors gain little from 10 scans a second and
  // each scan costs a mapping update, so 0.5 s keeps whole runs fast.
  double sensor_scan_period_s = 0.5;
  // Registration of sensors against the robot's map every this many simulated seconds.
  double registration_period_s = 10.0;
  // Particles of the robot's grid FastSLAM (the original system used 30).
  uint32_t robot_particles = 30;
  // Stop after this many simulated seconds from the start; none: when the robot's path ends.
  std::optional<double> end_time_s;
  // Stop after this many wall-clock seconds whatever the simulated time; none: no limit.
  std::optional<double> max_wall_time_s;
  // Register the sensors against the ground-truth world instead of the robot's SLAM map:
  // a diagnostic that separates the registration's own error from the robot map's.
  bool register_against_world = false;
  // The robot's FastSLAM also weighs its particles by the locked sensors' maps placed at
  // their estimates (slam.use_sensor_maps: the original system's "mutual" correction).
  bool robot_uses_sensor_maps = false;
  // The robot maps with robot_node's back end (submaps, pose graph, loop closure) on its
  // odometry instead of the particle filter alone (robot_node --backend on).
  bool robot_backend = false;
  // Off: the back end searches no loop closure, a robot that never recognises where it has
  // been (what the joint graph's sensors alone then close; a measurement, not a setting).
  bool robot_loop_closure = true;
  // At the end of the run, the locked sensors are put into the back end's pose graph, tied
  // to the finished submaps they register against, and the whole is solved (map joining,
  // fusion/joint_graph.hpp); summary.json gives the figures with and without. Needs
  // robot_backend.
  bool joint_graph = false;
};

struct ScenarioSpec {
  std::filesystem::path source;  // the file it was read from (for messages; may be empty)
  std::string name;              // optional `name:`; default: the file's stem
  WorldSpec world;
  RobotSpec robot;
  std::vector<SensorSpec> sensors;
  RunSpec run;
};

// Reads and checks a scenario file: unknown keys, wrong types, out-of-range values,
// non-finite numbers, unknown model names and duplicate sensor ids are config::ConfigError
// naming the file and the key (and the sensor id for sensor entries). Does not build the
// world: see build_world() and validate_scenario().
// kOptional: `sensors` may be left out or empty (a template for sensornet-scenario
// --generate, which places them).
enum class SensorList { kRequired, kOptional };
ScenarioSpec load_scenario(const std::filesystem::path& file,
                           SensorList sensors = SensorList::kRequired);
// The same from text; relative paths are taken from base_dir.
ScenarioSpec parse_scenario(const std::string& yaml, const std::string& source_name,
                            const std::filesystem::path& base_dir,
                            SensorList sensors = SensorList::kRequired);

// The model names a scenario may use: "urg04lx" (URG-04LX-UG01) and "utm30lx" (UTM-30LX).
// Throws std::invalid_argument for any other name.
sim::DeviceModel device_model(const std::string& name);
bool known_model(const std::string& name);

// The ground-truth world (a CARMEN log mapped at its poses, or a map_server map). Throws
// std::runtime_error naming the file on failure.
std::shared_ptr<sim::World> build_world(const ScenarioSpec& spec);
// The world's grid itself (what build_world wraps).
OccupancyGrid world_grid(const ScenarioSpec& spec);

// Throws config::ConfigError naming the sensor id (and the scenario file) when a sensor's
// pose is outside the world's grid, on a wall cell, or on an unknown (-1) cell (never
// observed: outside the building or inside a solid block, so no place to mount a sensor);
// when ids repeat or are empty, when a pose or guess has a non-finite number, or when a
// model name is unknown (load_scenario already checks the last three; this repeats them
// for specs built in code). Guesses may lie anywhere: they are only guesses.
void validate_sensor_poses(const ScenarioSpec& spec, const sim::World& world);
// Throws config::ConfigError naming the waypoint when one is outside the world, on a wall
// or unknown cell, or when the straight leg to it crosses a wall cell. Trajectory paths are not
// checked (a reference trajectory was driven by a real robot).
void validate_waypoints(const ScenarioSpec& spec, const sim::World& world);
// Throws config::ConfigError naming the run knob whose companion is missing or in conflict
// (run.joint_graph or run.robot_loop_closure: false without run.robot_backend; the back end
// with run.robot_uses_sensor_maps). parse_scenario and run_scenario call it, so a spec
// changed in code (command-line overrides) is held to the file's rule.
void check_run(const ScenarioSpec& spec);
// Both of the above.
void validate_scenario(const ScenarioSpec& spec, const sim::World& world);

// The simulated robot's options for this scenario on `world` (loads the reference
// trajectory for trajectory paths). The lidar sensor id is "robot".
robot_sim::SimRobotOptions robot_options(const ScenarioSpec& spec,
                                         std::shared_ptr<const sim::World> world);

}  // namespace sensornet::scenario

#pragma once
// Sensors placed in a building as a person mounting them would: on a wall or in a corner
// (the nearest wall 0.15-0.3 m away), facing into the room (away from the walls beside
// it, within 30 deg), within reach of the robot's path, seeing enough structure (a
// simulated scan with enough returns), and spread over the whole building (farthest-point
// selection over the acceptable places, so some are places the robot reaches late). No
// guesses: the system has to find every one. Deterministic for a seed.
//
//   const auto world = scenario::build_world(spec);
//   const auto path = scenario::robot_path(spec, world);
//   const auto placed = scenario::place_sensors(*world, path, {.count = 12, .seed = 3});

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/scenario/scenario_spec.hpp"
#include "sensornet/sim/world.hpp"

namespace sensornet::scenario {

struct PlacementOptions {
  std::size_t count = 12;  // sensors, >= 1
  uint64_t seed = 1;       // candidate sampling and headings
  std::string model = "urg04lx";
  double wall_min = 0.15;        // m: the nearest wall at least this far
  double wall_max = 0.30;        // m: ... and at most this far (mounted on it)
  double reach = 3.0;            // m: at most this far from the robot's path
  double heading_jitter = 0.52;  // rad: facing within this of straight away from the walls
  double min_ahead = 1.0;        // m of free space straight ahead (into the room, not an alcove)
  double min_returns = 0.3;      // of the model's beams returning within its range, 0..1
  std::size_t candidates_per_sensor = 40;  // acceptable places collected per sensor asked
  double corner_share = 1.0 / 3.0;         // of the sensors taken from corners while any are left
  // Of the sensors taken from door jambs (after the corners) while any are left: on a wall
  // that ends within 0.5 m beside the sensor at an opening at least a door wide (a door, or
  // a wider passage: the sensor sees through it into the next space). Jambs are
  // looked for only when this is above 0, so the generated benchmarks keep their places and
  // names.
  double jamb_share = 0.0;
  void validate() const;  // throws std::invalid_argument naming the field
};

struct PlacedSensor {
  SensorSpec spec;           // id, true pose, model; no guess
  std::string kind;          // "wall", "corner" (walls on both sides within 0.5 m) or "jamb"
  double path_distance = 0;  // m to the nearest point of the robot's path
  double returns = 0;        // fraction of the beams that returned
};

// The robot's path in the world frame: the waypoints, or the trajectory's positions.
std::vector<Point2D> robot_path(const ScenarioSpec& spec, std::shared_ptr<const sim::World> world);

// Throws std::invalid_argument for bad options or an empty path, std::runtime_error when
// fewer than options.count acceptable places exist (naming how many were found).
std::vector<PlacedSensor> place_sensors(std::shared_ptr<const sim::World> world,
                                        const std::vector<Point2D>& path,
                                        const PlacementOptions& options);

// A scenario file for `spec`'s world and robot with `sensors` (spec's own sensors are
// replaced): the world and robot blocks as given (paths relative to `file_dir`, where the
// file will be written; the robot's odometry noise and the run knobs at their defaults),
// one line per sensor with its kind.
std::string scenario_yaml(const ScenarioSpec& spec, const std::vector<PlacedSensor>& sensors,
                          const PlacementOptions& options, const std::filesystem::path& file_dir);

}  // namespace sensornet::scenario

#pragma once
// A whole scenario in one process, deterministically, through the code the nodes run: the
// simulated robot (robot_sim) feeding robot_node's SLAM (FastSLAM, or with run.robot_backend
// its back end), simulated fixed sensors
// feeding sensor_node's LocalMapper, and fusion_server's FusionCore registering them
// against the robot's map as it grows and joining the maps. Simulated time drives
// everything, so the same scenario gives the same result on every run and any machine.
//
// The robot is visible to the fixed sensors (a 0.25 m disc at its true position), so they
// report motion as it passes, like the original system's moving-object detection; that
// is one of fusion_server's registration triggers.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/fusion/fusion_core.hpp"
#include "sensornet/fusion/joint_graph.hpp"
#include "sensornet/scenario/scenario_spec.hpp"

namespace sensornet::scenario {

struct SensorOutcome {
  std::string id;
  Pose2D truth;
  std::optional<Pose2D> guess;
  RegistrationState state = RegistrationState::kUnregistered;
  std::optional<Pose2D> estimate;        // when it has one (locked, or displaced)
  std::optional<double> locked_after_s;  // simulated seconds from the start
  double position_error = 0.0;           // m (estimate vs truth), when estimated
  double heading_error = 0.0;            // rad, absolute
  uint64_t attempts = 0;
  fusion::RegistrationResult last;  // the last registration's figures (diagnostics)
  // The original system's method on the same final maps, as the baseline: point-to-point
  // ICP of the local map's walls against the robot map's, from the guess (sensors with a
  // guess only).
  std::optional<Pose2D> baseline;
  double baseline_position_error = 0.0;
  double baseline_heading_error = 0.0;
  std::string last_rejection;  // the gate's reason at the last failed try
  std::string reason;          // why it ends in its state (fusion::SensorRecord::reason)
  uint64_t unlocks = 0;        // locks withdrawn on the way
  // With run.joint_graph, a locked sensor's pose out of the joint graph of the robot's
  // submaps and the sensors (fusion/joint_graph.hpp).
  std::optional<fusion::JointSensorResult> joint;
  double joint_position_error = 0.0;
  double joint_heading_error = 0.0;
};

// run.joint_graph: the robot's back-end graph with the locked sensors added, solved once at
// the end of the run, beside the figures without it.
struct JointOutcome {
  std::vector<TimedPose2D> trajectory;  // the robot's scans at the joint solve's poses
  OccupancyGrid global_map;             // the robot map at those poses, joined with the sensors'
  std::size_t submaps = 0;              // finished submaps offered
  std::size_t sensor_edges = 0;
  std::size_t matches_tried = 0;
  double match_s = 0.0;
  double solve_s = 0.0;
  int solver_iterations = 0;
};

// One registration attempt as the fusion core made it, with the truth beside it: how a
// sensor came to be locked (or not), attempt by attempt.
struct AttemptRecord {
  double t = 0.0;  // s since the start
  std::string sensor;
  std::string trigger;
  std::string state_after;
  fusion::RegistrationResult result;
  Pose2D truth;
};

struct ScenarioResult {
  std::vector<SensorOutcome> sensors;
  std::vector<AttemptRecord> attempts;  // in order
  std::vector<TimedPose2D> trajectory;  // FastSLAM's best particle's, or the back end's
  std::vector<TimedPose2D> truth;       // the robot's true poses at the same stamps
  OccupancyGrid robot_map;
  OccupancyGrid global_map;  // empty (0 x 0) when the run stopped before the robot's first map
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double slam_s = 0.0;                    // wall time in the robot's SLAM
  double sensors_s = 0.0;                 // wall time simulating and mapping the sensors
  double fusion_s = 0.0;                  // wall time in the fusion core (all of it)
  std::vector<double> registration_ms;    // each registration: global search + ICP
  std::vector<double> search_ms, icp_ms;  // its parts
  uint64_t robot_scans = 0;
  uint64_t sensor_scans = 0;
  uint64_t motion_events = 0;
  uint64_t recorded_messages = 0;  // into RunnerOptions::record
  std::optional<JointOutcome> joint;
  bool interrupted = false;  // RunnerOptions::stop ended the run before its end
};

struct RunnerOptions {
  // Called now and then with the fraction of the path done and a one-line status.
  std::function<void(double, const std::string&)> progress;
  // When set: an MCAP recording of what the simulated robot and sensors would publish
  // (robot/odom, robot/scan, sensor/scan, sensor/local_map, sensor/motion, status) on the
  // simulated clock; the same scenario gives the same bytes (src/scenario_recorder.hpp).
  // The recording is written under a temporary name and renamed into place when complete.
  std::filesystem::path record;
  // When it turns true (a signal) the run ends after the step at hand, as if the scenario
  // ended there: the last round, the results and the recording are those of the time so far.
  const std::atomic<bool>* stop = nullptr;
};

// Throws config::ConfigError for an invalid scenario (naming the sensor or key), and for a
// recording asked of a run that stops on wall time (run.max_wall_time_s: not reproducible).
ScenarioResult run_scenario(const ScenarioSpec& spec, const RunnerOptions& options = {});

// DIR/sensors.csv, DIR/global.{pgm,yaml,png} (when there is a global map: not for a run
// stopped before the robot's first map), DIR/trajectory.txt, DIR/summary.json,
// DIR/registrations.jsonl (one line per attempt); with the joint graph also
// DIR/joint_global.{pgm,yaml,png} and DIR/joint_trajectory.txt. Each whole or not at all
// (sensornet/io/atomic_file.hpp); throws naming a file that cannot be written.
void write_scenario_outputs(const std::filesystem::path& dir, const ScenarioSpec& spec,
                            const ScenarioResult& result);

}  // namespace sensornet::scenario

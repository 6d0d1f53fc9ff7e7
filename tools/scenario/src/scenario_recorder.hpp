#pragma once
// What the simulated robot and sensors of a scenario would publish, into an MCAP recording
// on the scenario's simulated clock (log time = the message's stamp): robot/odom and
// robot/scan as the simulated robot node sends them, each sensor's scans and motion as
// sensor_node sends them, its local map and its status on sensor_node's default schedule
// (deploy/config/sensor-sim.yaml: the map every 1 s when 0.5 % of it changed, the first one
// regardless; the status every 1 s), and the simulated robot's status. The same scenario
// gives the same bytes: it is a deterministic input for the nodes' runs over recordings.
//
// Recording only observes: the scenario's own results are the same with or without it.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sensornet/recording/recording_reader.hpp"
#include "sensornet/recording/recording_writer.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/sensor_node/local_mapper.hpp"

namespace sensornet::scenario {

class ScenarioRecorder {
 public:
  // `sensor_ids`: the fixed sensors, by index; `start`: the scenario's start (s).
  ScenarioRecorder(const std::filesystem::path& file, std::vector<std::string> sensor_ids,
                   double start);

  void robot_step(const robot_sim::RobotStep& step, const robot_sim::SimulatedRobot& robot);
  // A fixed sensor's scan at t, after its mapper processed it (`result`).
  void sensor_scan(std::size_t index, double t, const LaserScan& scan,
                   const sensor_node::ScanResult& result, sensor_node::LocalMapper& mapper);
  // Writes what was added since the last flush in log-time order (ties in the order added).
  void flush();
  // The sensors' last maps and statuses (sensor_node sends them when it stops) at t, or at
  // the last log time if that is later; then closes the file.
  void finish(double t, const std::vector<sensor_node::LocalMapper*>& mappers,
              const robot_sim::SimulatedRobot& robot);

  uint64_t messages() const { return writer_.messages(); }

 private:
  struct Pending {
    uint64_t log_time;
    std::string_view topic;
    recording::AnyMessage message;
  };
  struct SensorState {
    double next_map = 0.0;
    double next_status = 0.0;
    uint64_t maps = 0;
    uint64_t invalid_beams = 0;
    uint64_t no_return_beams = 0;
  };
  void add(std::string_view topic, recording::AnyMessage message, const Time& stamp);
  void sensor_status(std::size_t index, double t, const sensor_node::LocalMapper& mapper);
  void robot_status(double t, const robot_sim::SimulatedRobot& robot);

  recording::RecordingWriter writer_;
  std::vector<std::string> ids_;
  double start_;
  uint64_t last_log_time_ = 0;
  std::vector<SensorState> sensors_;
  double next_robot_status_;
  std::vector<Pending> pending_;
};

}  // namespace sensornet::scenario

#include "scenario_recorder.hpp"

#include <algorithm>

#include "sensornet/dds/topics.hpp"
#include "sensornet/version.hpp"

namespace sensornet::scenario {
namespace {

// sensor_node's defaults (sensor_node_options.hpp: PublishOptions) and the simulated
// robot node's status period.
constexpr double kMapPeriod = 1.0;
constexpr double kMapChangeFraction = 0.005;
constexpr double kStatusPeriod = 1.0;

constexpr std::string_view kVendor = "scenario";  // no DDS: the scenario runner wrote it

}  // namespace

ScenarioRecorder::ScenarioRecorder(const std::filesystem::path& file,
                                   std::vector<std::string> sensor_ids, double start)
    : writer_(file),
      ids_(std::move(sensor_ids)),
      start_(start),
      sensors_(ids_.size(), SensorState{start + kMapPeriod, start}),
      next_robot_status_(start) {}

void ScenarioRecorder::add(std::string_view topic, recording::AnyMessage message,
                           const Time& stamp) {
  pending_.push_back({static_cast<uint64_t>(std::max<int64_t>(0, stamp.nanoseconds())), topic,
                      std::move(message)});
}

void ScenarioRecorder::robot_step(const robot_sim::RobotStep& step,
                                  const robot_sim::SimulatedRobot& robot) {
  if (step.kind == robot_sim::StepKind::kOdometry) {
    add(topics::kRobotOdometry.name, step.odom, step.stamp);
  } else {
    add(topics::kRobotScan.name, step.scan, step.stamp);
  }
  const double t = step.stamp.seconds();
  if (t >= next_robot_status_) {
    next_robot_status_ = t + kStatusPeriod;
    robot_status(t, robot);
  }
}

void ScenarioRecorder::robot_status(double t, const robot_sim::SimulatedRobot& robot) {
  NodeStatus s;
  s.header.stamp = Time::from_seconds(t);
  s.node_id = robot.options().robot_id;
  s.role = "robot-sim";
  s.version = kVersion;
  s.vendor = kVendor;
  s.uptime_s = t - start_;
  s.counters = {{"odometry", robot.odometry_count()},
                {"scans", robot.scan_count()},
                {"progress_permille", static_cast<uint64_t>(robot.progress() * 1000.0)}};
  add(topics::kStatus.name, std::move(s), Time::from_seconds(t));
}

void ScenarioRecorder::sensor_scan(std::size_t index, double t, const LaserScan& scan,
                                   const sensor_node::ScanResult& result,
                                   sensor_node::LocalMapper& mapper) {
  SensorState& s = sensors_[index];
  s.invalid_beams += result.insert.invalid_beams;
  s.no_return_beams += result.insert.no_return_beams;
  add(topics::kSensorScan.name, scan, scan.header.stamp);
  if (result.motion) add(topics::kSensorMotion.name, *result.motion, result.motion->header.stamp);
  const Time stamp = Time::from_seconds(t);
  if (t >= s.next_map) {
    s.next_map = t + kMapPeriod;
    if (s.maps == 0 || mapper.changed_fraction() >= kMapChangeFraction) {
      add(topics::kSensorMap.name, mapper.map_message(stamp), stamp);
      mapper.mark_published();
      ++s.maps;
    }
  }
  if (t >= s.next_status) {
    s.next_status = t + kStatusPeriod;
    sensor_status(index, t, mapper);
  }
}

void ScenarioRecorder::sensor_status(std::size_t index, double t,
                                     const sensor_node::LocalMapper& mapper) {
  const SensorState& s = sensors_[index];
  NodeStatus st;
  st.header.stamp = Time::from_seconds(t);
  st.node_id = ids_[index];
  st.role = "sensor";
  st.version = kVersion;
  st.vendor = kVendor;
  st.uptime_s = t - start_;
  st.counters = {{"scans", mapper.scans()},
                 {"maps_published", s.maps},
                 {"motion_events", mapper.motion_events()},
                 {"invalid_beams", s.invalid_beams},
                 {"no_return_beams", s.no_return_beams},
                 {"bad_frames", 0},
                 {"resyncs", 0},
                 {"reopens", 0},
                 {"timeouts", 0}};
  add(topics::kStatus.name, std::move(st), Time::from_seconds(t));
}

void ScenarioRecorder::flush() {
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const Pending& a, const Pending& b) { return a.log_time < b.log_time; });
  for (const Pending& p : pending_) {
    std::visit([&](const auto& m) { writer_.write(p.topic, m, p.log_time); }, p.message);
    last_log_time_ = std::max(last_log_time_, p.log_time);
  }
  pending_.clear();
}

void ScenarioRecorder::finish(double t, const std::vector<sensor_node::LocalMapper*>& mappers,
                              const robot_sim::SimulatedRobot& robot) {
  flush();
  const Time stamp =
      std::max(Time::from_seconds(t), Time::from_nanoseconds(static_cast<int64_t>(last_log_time_)));
  t = stamp.seconds();
  for (std::size_t i = 0; i < mappers.size(); ++i) {
    add(topics::kSensorMap.name, mappers[i]->map_message(stamp), stamp);
    mappers[i]->mark_published();
    ++sensors_[i].maps;
    sensor_status(i, t, *mappers[i]);
  }
  robot_status(t, robot);
  flush();
  writer_.close();
}

}  // namespace sensornet::scenario

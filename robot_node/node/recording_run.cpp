#include "recording_run.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "process_usage.hpp"
#include "sensornet/dds/topics.hpp"
#include "sensornet/io/atomic_file.hpp"
#include "sensornet/recording/recording_writer.hpp"
#include "sensornet/recording/topic_types.hpp"
#include "sensornet/robot_node/robot_core.hpp"
#include "sensornet/version.hpp"
#include "slam_outputs.hpp"

namespace sensornet::robot_node {
namespace {

std::string names(const std::vector<std::filesystem::path>& files) {
  std::string s;
  for (const auto& f : files) s += (s.empty() ? "" : ", ") + f.string();
  return s;
}

}  // namespace

RecordingRunResult run_recording(
    const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out_dir,
    const RobotNodeOptions& options,
    const std::function<void(double, const slam::FastSlamStats&)>& progress,
    const std::atomic<bool>* stop) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  recording::RecordingReader reader(inputs);
  recording::require_system_types(reader.channels());
  recording::PlaybackOptions play;
  play.topics = {std::string(topics::kRobotOdometry.name), std::string(topics::kRobotScan.name)};
  if (options.slam.use_sensor_maps) {
    play.topics.emplace_back(topics::kSensorPose.name);
    play.topics.emplace_back(topics::kSensorMap.name);
  }
  std::filesystem::create_directories(out_dir);
  io::TemporaryPath mcap_file(out_dir / "robot.mcap");
  recording::RecordingWriter writer(mcap_file.path());
  RobotCore core(options, "offline", 0.0);

  bool started = false;
  uint64_t t0 = 0, last = 0;
  const double span = static_cast<double>(reader.end_time_ns() - reader.start_time_ns());
  auto write = [&](const RobotOutputs& out, uint64_t log_time) {
    if (out.pose) writer.write(topics::kRobotPose.name, *out.pose, log_time);
    if (out.trajectory) writer.write(topics::kRobotTrajectory.name, *out.trajectory, log_time);
    if (out.map) writer.write(topics::kRobotMap.name, *out.map, log_time);
    // The submaps before the graph that names them, as live (map joining reads both).
    for (const OccupancyGrid& g : out.submaps) writer.write(topics::kRobotSubmap.name, g, log_time);
    if (out.graph) writer.write(topics::kRobotGraph.name, *out.graph, log_time);
    if (out.status) writer.write(topics::kStatus.name, *out.status, log_time);
  };
  uint64_t scans_seen = 0;
  bool interrupted = false;
  const recording::PlaybackStats playback =
      reader.play(play, [&](const recording::RecordedMessage& m) {
        if (stop != nullptr && stop->load()) {
          interrupted = true;
          return false;
        }
        if (!started) t0 = m.log_time_ns;
        started = true;
        last = m.log_time_ns;
        const std::string& topic = m.channel->topic;
        if (topic == topics::kRobotOdometry.name) {
          core.on_odometry(std::get<Odometry>(m.message));
        } else if (topic == topics::kRobotScan.name) {
          core.on_scan(std::get<LaserScan>(m.message));
        } else if (topic == topics::kSensorPose.name) {
          core.on_sensor_estimate(std::get<SensorPoseEstimate>(m.message));
        } else if (topic == topics::kSensorMap.name) {
          core.on_sensor_map(std::get<OccupancyGrid>(m.message));
        }
        const double now = static_cast<double>(m.log_time_ns - t0) * 1e-9;
        write(core.tick(now, Time::from_nanoseconds(static_cast<int64_t>(m.log_time_ns))),
              m.log_time_ns);
        const slam::FastSlamStats stats = core.pipeline().stats();
        if (progress && stats.scans != scans_seen && stats.scans % 25 == 0) {
          progress(
              span > 0.0 ? static_cast<double>(m.log_time_ns - reader.start_time_ns()) / span : 1.0,
              stats);
        }
        scans_seen = stats.scans;
        return true;
      });
  if (playback.undecodable > 0) {
    spdlog::warn("{} undecodable message(s) skipped; the first: {}", playback.undecodable,
                 playback.first_error);
  }
  for (const std::string& line : recording::damage_warnings(playback)) spdlog::warn("{}", line);
  if (core.pipeline().stats().scans == 0) {
    if (interrupted) {  // stopped before the first scan: no map, no robot.mcap
      RecordingRunResult r;
      r.playback = playback;
      r.interrupted = true;
      return r;
    }
    throw std::runtime_error(names(inputs) + ": no scan of robot '" + options.live.robot_id +
                             "' placed (" + std::string(topics::kRobotScan.name) + " with " +
                             std::string(topics::kRobotOdometry.name) + " covering it)");
  }
  write(core.finish(static_cast<double>(last - t0) * 1e-9,
                    Time::from_nanoseconds(static_cast<int64_t>(last))),
        last);
  writer.close();
  mcap_file.commit();
  if (progress && !interrupted) progress(1.0, core.pipeline().stats());

  write_slam_outputs(out_dir, core.pipeline(), options.live.robot_id);

  RecordingRunResult r;
  r.stats = core.pipeline().stats();
  r.playback = playback;
  r.scans_dropped = core.scans_dropped();
  r.odometry_out_of_order = core.odometry_out_of_order();
  r.published = writer.counts();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cpu_time_s = cpu_seconds() - cpu0;
  r.peak_rss_mb = peak_rss_mb();
  r.interrupted = interrupted;

  // No timings, no thread count and no directories: two runs over the same input give the
  // same bytes.
  nlohmann::json j;
  j["version"] = kVersion;
  j["inputs"] = nlohmann::json::array();
  for (const auto& f : inputs) j["inputs"].push_back(f.filename().string());
  j["robot_id"] = options.live.robot_id;
  j["particles"] = options.slam.particles;
  j["seed"] = options.slam.seed;
  j["use_sensor_maps"] = options.slam.use_sensor_maps;
  j["messages"] = playback.messages;
  j["undecodable_messages"] = playback.undecodable;
  j["rejected_inputs"] = core.rejections().total();
  j["rejected"] = core.rejections().by_reason();
  j["odometry_resets"] = core.odometry_resets();
  j["first_log_time_ns"] = playback.first_log_time_ns;
  j["last_log_time_ns"] = playback.last_log_time_ns;
  if (playback.scanned_files > 0 || playback.damaged_chunks > 0) {  // an intact input: as before
    j["scanned_files"] = playback.scanned_files;
    j["damaged_chunks"] = playback.damaged_chunks;
  }
  add_slam_stats(j, core.pipeline(), false);
  j["scans_dropped"] = r.scans_dropped;
  j["odometry_out_of_order"] = r.odometry_out_of_order;
  j["published"] = r.published;
  if (interrupted) j["interrupted"] = true;
  io::write_file(out_dir / "stats.json", j.dump(2) + "\n");
  return r;
}

}  // namespace sensornet::robot_node

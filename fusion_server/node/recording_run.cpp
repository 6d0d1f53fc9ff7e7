#include "recording_run.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sensornet/dds/topics.hpp"
#include "sensornet/fusion_server/fusion_driver.hpp"
#include "sensornet/io/atomic_file.hpp"
#include "sensornet/recording/recording_writer.hpp"
#include "sensornet/recording/topic_types.hpp"

namespace sensornet::fusion_server {
namespace {

std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string estimates_csv(const FusionDriver& driver) {
  std::string csv = "sensor_id,state,x,y,theta,fit_score,overlap,reason\n";
  for (const auto& [id, r] : driver.core().sensors()) {
    csv += id + ',' + std::string(to_string(r.state)) + ',';
    // As published: at its joint pose where the map joining placed it.
    SensorPoseEstimate e;
    e.sensor_id = id;
    e.pose = r.estimate;
    e.reason = r.reason;
    if (r.has_estimate) {
      driver.place_jointly(e);
      const Pose2D& p = e.pose.pose;
      csv += exact(p.x) + ',' + exact(p.y) + ',' + exact(p.theta) + ',';
    } else {
      csv += ",,,";
    }
    csv += exact(r.fit_score) + ',' + exact(r.overlap) + ",\"";
    // RFC 4180: the reason is quoted (it holds commas), its quotes doubled.
    for (const char c : e.reason) csv += c == '"' ? std::string("\"\"") : std::string(1, c);
    csv += "\"\n";
  }
  return csv;
}

RecordingRunResult run_recording(const std::vector<std::filesystem::path>& inputs,
                                 const FusionServerOptions& options,
                                 const std::function<void(double, const std::string&)>& progress,
                                 const std::atomic<bool>* stop) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::filesystem::path& out_dir = options.server.output_dir;
  recording::RecordingReader reader(inputs);
  recording::require_system_types(reader.channels());
  recording::PlaybackOptions play;
  for (std::string_view t :
       {topics::kSensorMap.name, topics::kSensorScan.name, topics::kSensorMotion.name,
        topics::kStatus.name, topics::kRobotMap.name, topics::kRobotGraph.name,
        topics::kRobotSubmap.name})
    play.topics.emplace_back(t);
  std::filesystem::create_directories(out_dir);
  io::TemporaryPath mcap_file(out_dir / "fusion.mcap");
  recording::RecordingWriter writer(mcap_file.path());
  // A run over a recording starts from nothing: a state left by an earlier run would make
  // the same input give other outputs.
  FusionDriver driver(options, {.vendor = "offline", .resume = false, .save_periodically = false},
                      0.0);

  auto write = [&](const FusionOutputs& out, uint64_t log_time) {
    for (const SensorPoseEstimate& e : out.estimates)
      writer.write(topics::kSensorPose.name, e, log_time);
    if (out.global_map) writer.write(topics::kGlobalMap.name, *out.global_map, log_time);
    if (out.status) writer.write(topics::kStatus.name, *out.status, log_time);
  };
  bool started = false;
  uint64_t t0 = 0, last = 0;
  const double span = static_cast<double>(reader.end_time_ns() - reader.start_time_ns());
  double next_progress = 0.0;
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
        const double now = static_cast<double>(m.log_time_ns - t0) * 1e-9;
        // What fell due since the last message, at its own time (the live loop ticks between
        // messages too).
        for (double due = driver.next_due(); due < now; due = driver.next_due()) {
          const uint64_t at = t0 + static_cast<uint64_t>(std::llround(due * 1e9));
          write(driver.tick(due, Time::from_nanoseconds(static_cast<int64_t>(at))), at);
        }
        const std::string& topic = m.channel->topic;
        if (topic == topics::kSensorMap.name) {
          driver.on_local_map(std::get<OccupancyGrid>(m.message), now);
        } else if (topic == topics::kSensorScan.name) {
          driver.on_scan(std::get<LaserScan>(m.message), now);
        } else if (topic == topics::kSensorMotion.name) {
          driver.on_motion(std::get<MotionEvent>(m.message), now);
        } else if (topic == topics::kStatus.name) {
          driver.on_status(std::get<NodeStatus>(m.message), now);
        } else if (topic == topics::kRobotMap.name) {
          driver.on_robot_map(std::get<OccupancyGrid>(m.message), now);
        } else if (topic == topics::kRobotGraph.name) {
          driver.on_robot_graph(std::get<RobotGraph>(m.message), now);
        } else if (topic == topics::kRobotSubmap.name) {
          driver.on_robot_submap(std::get<OccupancyGrid>(m.message), now);
        }
        write(driver.tick(now, Time::from_nanoseconds(static_cast<int64_t>(m.log_time_ns))),
              m.log_time_ns);
        const double f =
            span > 0.0 ? static_cast<double>(m.log_time_ns - reader.start_time_ns()) / span : 1.0;
        if (progress && f >= next_progress) {
          next_progress = f + 0.01;
          std::size_t locked = 0;
          for (const auto& [id, r] : driver.core().sensors())
            locked += r.state == RegistrationState::kLocked;
          progress(f, "t " + std::to_string(static_cast<long long>(now)) + " s, " +
                          std::to_string(locked) + "/" +
                          std::to_string(driver.core().sensors().size()) + " sensors locked, " +
                          std::to_string(driver.core().registrations()) + " registrations");
        }
        return true;
      });
  if (playback.undecodable > 0) {
    spdlog::warn("{} undecodable message(s) skipped; the first: {}", playback.undecodable,
                 playback.first_error);
  }
  for (const std::string& line : recording::damage_warnings(playback)) spdlog::warn("{}", line);
  write(driver.finish(static_cast<double>(last - t0) * 1e-9,
                      Time::from_nanoseconds(static_cast<int64_t>(last))),
        last);
  writer.close();
  mcap_file.commit();
  // The final save (state, global map files): its error is the run's.
  if (!driver.save_error().empty()) throw std::runtime_error(driver.save_error());
  io::write_file(out_dir / "estimates.csv", estimates_csv(driver));

  RecordingRunResult r;
  r.playback = playback;
  r.sensors = driver.core().sensors().size();
  for (const auto& [id, s] : driver.core().sensors())
    r.locked += s.state == RegistrationState::kLocked;
  r.registrations = driver.core().registrations();
  r.rejected_inputs = driver.rejected_inputs();
  r.published = writer.counts();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.interrupted = interrupted;
  return r;
}

}  // namespace sensornet::fusion_server

#include "offline_run.hpp"

#include <spdlog/spdlog.h>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "process_usage.hpp"
#include "sensornet/io/atomic_file.hpp"
#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/robot_node/carmen_input.hpp"
#include "sensornet/validation/message_checks.hpp"
#include "sensornet/validation/rejection_log.hpp"
#include "sensornet/version.hpp"
#include "slam_outputs.hpp"

namespace sensornet::robot_node {

OfflineResult run_offline(const std::filesystem::path& log, const std::filesystem::path& out_dir,
                          const RobotNodeOptions& node_options,
                          const std::function<void(double, const slam::FastSlamStats&)>& progress,
                          const std::atomic<bool>* stop) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  logs::ReaderOptions ro;
  ro.sensor_id = "robot";
  ro.read_params = true;  // the laser's mounting offset
  // The whole log in memory: a few MB of text (the 2 691 s Intel log: 13 631 scans), and
  // the mounting and odometry interpolation need to see all of it first.
  const logs::ScanLog carmen = logs::read_log(log, ro);
  if (carmen.scans.empty()) throw std::runtime_error(log.string() + ": no laser scans in the log");
  if (!carmen.stats.stream_error.empty()) {
    spdlog::warn("{} (kept the {} scans before it)", carmen.stats.stream_error,
                 carmen.scans.size());
  }
  if (carmen.stats.malformed > 0) {
    spdlog::warn("{}: {} malformed lines skipped; first: {}", log.string(), carmen.stats.malformed,
                 carmen.stats.first_error);
  }
  const slam::FastSlamOptions& options = node_options.slam;
  slam::FastSlamOptions slam_options = options;
  const CarmenInput input = prepare_carmen_input(carmen, options.scan.mounting, node_options.input);
  slam_options.scan.mounting = input.mounting;
  spdlog::info(
      "{}: {} scans, {} odometry lines; odometry at scan time: {} interpolated, {} from the scan "
      "line; laser mounting ({}) x {:.3f} y {:.3f} theta {:.4f}",
      log.string(), carmen.scans.size(), carmen.odometry.size(), input.interpolated,
      input.from_scan_line, input.mounting_source, input.mounting.x, input.mounting.y,
      input.mounting.theta);
  if (input.odometry_lines_rejected + input.scan_odometry_rejected > 0) {
    spdlog::warn(
        "{}: non-finite odometry (first at line {}): {} ODOM lines left out, {} scans given "
        "the previous scan's odometry",
        log.string(), input.first_rejected_line, input.odometry_lines_rejected,
        input.scan_odometry_rejected);
  }
  if (input.odometry_steps_rejected + input.odometry_resets > 0) {
    spdlog::warn(
        "{}: odometry steps no robot can make (first at line {}): {} ODOM lines left out, {} "
        "lasting jumps taken as resets (input.max_speed {} m/s, max_turn_rate {} rad/s)",
        log.string(), input.first_rejected_line, input.odometry_steps_rejected,
        input.odometry_resets, node_options.input.max_speed, node_options.input.max_turn_rate);
  }
  if (input.steps_reversed > 0) {
    spdlog::warn(
        "{}: the odometry moves forward in {} of its steps while its velocity says the robot "
        "backs up ({} steps agree); those steps were turned round (robot_node/include/sensornet/"
        "robot_node/carmen_input.hpp)",
        log.string(), input.steps_reversed, input.steps_agreeing);
  } else if (input.steps_contradicted > 0) {
    spdlog::warn(
        "{}: in {} odometry steps the motion and the velocity disagree in sign, in {} they "
        "agree; left as logged",
        log.string(), input.steps_contradicted, input.steps_agreeing);
  }
  SlamPipeline slam(slam_options, node_options.backend);
  validation::RejectionLog rejections;
  bool interrupted = false;
  for (std::size_t i = 0; i < carmen.scans.size(); ++i) {
    // Between scans: what has been placed so far is a whole result to write.
    if (stop != nullptr && stop->load()) {
      interrupted = true;
      break;
    }
    const auto& line = carmen.scans[i];
    if (auto bad = validation::check_scan(line.scan, node_options.input)) {
      bad->detail = "line " + std::to_string(line.line) + ": " + bad->detail;
      rejections.record("scan", log.filename().string(), *bad);
      continue;
    }
    slam.add_scan(line.scan, input.odometry[i]);
    if (progress && i % 25 == 0) {
      progress(static_cast<double>(i + 1) / static_cast<double>(carmen.scans.size()), slam.stats());
    }
  }
  if (interrupted && slam.stats().scans == 0) {  // stopped before the first scan: no map
    OfflineResult r;
    r.log_scans = carmen.scans.size();
    r.interrupted = true;
    return r;
  }
  // Interrupted too: the back end's final solve over the scans it has, so that the path and
  // the map written agree.
  slam.finish();
  if (progress && !interrupted) progress(1.0, slam.stats());

  write_slam_outputs(out_dir, slam, "robot");

  OfflineResult r;
  r.stats = slam.stats();
  r.distinct_tiles = slam.front_end().distinct_tiles();
  if (const auto* back = slam.back_end()) r.backend = back->stats();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cpu_time_s = cpu_seconds() - cpu0;
  r.peak_rss_mb = peak_rss_mb();
  r.timestamps_unique = carmen.timestamps_increasing;
  r.log_scans = carmen.scans.size();
  r.interrupted = interrupted;
  nlohmann::json j;
  j["version"] = kVersion;
  j["log"] = log.string();
  j["particles"] = options.particles;
  j["seed"] = options.seed;
  add_slam_stats(j, slam, true);
  add_wire_sizes(j, slam, "robot");
  j["wall_time_s"] = r.wall_time_s;
  j["cpu_time_s"] = r.cpu_time_s;
  j["peak_rss_mb"] = r.peak_rss_mb;
  j["threads"] = options.threads;
  j["mounting"] = {input.mounting.x, input.mounting.y, input.mounting.theta};
  j["mounting_source"] = input.mounting_source;
  j["odometry_interpolated"] = input.interpolated;
  j["odometry_steps_reversed"] = input.steps_reversed;
  j["odometry_lines_rejected"] = input.odometry_lines_rejected;
  j["scan_odometry_rejected"] = input.scan_odometry_rejected;
  j["odometry_steps_rejected"] = input.odometry_steps_rejected;
  j["odometry_resets"] = input.odometry_resets;
  j["odometry_worst_step"] = input.odometry_worst_step;
  j["rejected_inputs"] = rejections.total();
  j["rejected"] = rejections.by_reason();
  j["timestamps_increasing"] = r.timestamps_unique;
  if (interrupted) {
    j["interrupted"] = true;
    j["log_scans"] = r.log_scans;
  }
  io::write_file(out_dir / "stats.json", j.dump(2) + "\n");
  return r;
}

}  // namespace sensornet::robot_node

#include "offline_run.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "process_usage.hpp"
#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/version.hpp"
#include "slam_outputs.hpp"

namespace sensornet::robot_node {

OfflineResult run_offline(const std::filesystem::path& log, const std::filesystem::path& out_dir,
                          const slam::FastSlamOptions& options,
                          const std::function<void(double, const slam::FastSlamStats&)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  logs::ReaderOptions ro;
  ro.sensor_id = "robot";
  ro.read_odometry = false;  // FLASER lines carry the odometry pose of each scan
  logs::CarmenReader reader(log, ro);
  slam::FastSlam slam(options);
  while (auto rec = reader.next_scan()) {
    slam.add_scan(rec->scan, rec->odom_pose);
    if (progress && slam.stats().scans % 25 == 0)
      progress(reader.progress().fraction(), slam.stats());
  }
  if (slam.stats().scans == 0)
    throw std::runtime_error(log.string() + ": no laser scans in the log");
  if (!reader.stats().stream_error.empty()) {
    std::fprintf(stderr, "warning: %s (kept the %llu scans before it)\n",
                 reader.stats().stream_error.c_str(),
                 static_cast<unsigned long long>(slam.stats().scans));
  }
  if (progress) progress(1.0, slam.stats());

  write_slam_outputs(out_dir, slam, "robot");

  OfflineResult r;
  r.stats = slam.stats();
  r.distinct_tiles = slam.distinct_tiles();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cpu_time_s = cpu_seconds() - cpu0;
  r.peak_rss_mb = peak_rss_mb();
  r.timestamps_unique = reader.timestamps_increasing();
  nlohmann::json j;
  j["version"] = kVersion;
  j["log"] = log.string();
  j["particles"] = options.particles;
  j["seed"] = options.seed;
  add_slam_stats(j, slam);
  j["wall_time_s"] = r.wall_time_s;
  j["cpu_time_s"] = r.cpu_time_s;
  j["peak_rss_mb"] = r.peak_rss_mb;
  j["threads"] = options.threads;
  j["timestamps_increasing"] = r.timestamps_unique;
  std::ofstream(out_dir / "stats.json") << j.dump(2) << '\n';
  return r;
}

}  // namespace sensornet::robot_node

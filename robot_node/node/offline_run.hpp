#pragma once
// robot_node's offline mode: FastSLAM over a CARMEN log as fast as possible, writing
// the trajectory, the map and statistics.

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>

#include "sensornet/backend/submap_backend.hpp"
#include "sensornet/robot_node/robot_node_options.hpp"
#include "sensornet/slam/fastslam.hpp"

namespace sensornet::robot_node {

struct OfflineResult {
  slam::FastSlamStats stats;
  std::optional<backend::BackendStats> backend;
  double wall_time_s = 0.0;
  double cpu_time_s = 0.0;
  double peak_rss_mb = 0.0;
  std::size_t distinct_tiles = 0;
  bool timestamps_unique = true;
  std::size_t log_scans = 0;  // scans in the log (stats.scans: those placed)
  bool interrupted = false;   // *stop was set before the last scan
};

// Writes out_dir/trajectory.txt, map.pgm + map.yaml, map.png and stats.json, each whole
// or not at all (sensornet/io/atomic_file.hpp); throws naming the file that could not be
// written. `progress(fraction)` is called now and then. When *stop turns true the run ends
// after the scan at hand and writes the outputs of the scans so far (stats.json then says
// "interrupted": true); before the first scan, nothing.
OfflineResult run_offline(
    const std::filesystem::path& log, const std::filesystem::path& out_dir,
    const RobotNodeOptions& options,
    const std::function<void(double, const slam::FastSlamStats&)>& progress = {},
    const std::atomic<bool>* stop = nullptr);

}  // namespace sensornet::robot_node

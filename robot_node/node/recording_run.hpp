#pragma once
// robot_node over recordings (MCAP, no DDS): the robot's odometry and scans (and, with
// slam.use_sensor_maps, fusion_server's estimates and the sensors' maps) from one or more
// files in log-time order through RobotCore, the live node's logic, clocked by log time.
// What the live node would have published goes into DIR/robot.mcap, stamped and logged at
// the log time of the message that caused it; so fusion_server's run over
// [recording, robot.mcap] sees the robot map when the live server would have.
//
// Same input, same bytes: every output file is a function of the input messages only (no
// wall clock, no timings, input files named without their directory; FastSLAM's particle
// updates do not depend on the number of threads).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sensornet/recording/recording_reader.hpp"
#include "sensornet/robot_node/robot_node_options.hpp"
#include "sensornet/slam/fastslam.hpp"

namespace sensornet::robot_node {

struct RecordingRunResult {
  slam::FastSlamStats stats;
  recording::PlaybackStats playback;
  uint64_t scans_dropped = 0;
  uint64_t odometry_out_of_order = 0;
  std::map<std::string, uint64_t> published;  // topic -> messages written to robot.mcap
  double wall_time_s = 0.0;
  double cpu_time_s = 0.0;
  double peak_rss_mb = 0.0;
  bool interrupted = false;  // *stop was set before the recordings' end
};

// Writes out_dir/trajectory.txt, map.pgm + map.yaml, map.png, stats.json and robot.mcap,
// each whole or not at all (robot.mcap under a temporary name until it is closed; see
// sensornet/io/atomic_file.hpp). `progress(fraction of the recording's span, stats)` is
// called now and then. When *stop turns true the run ends after the message at hand, as if
// the recordings ended there (stats.json then says "interrupted": true); before the first
// scan it writes nothing. Throws
// mcap::Error (naming the file and the offset) for a damaged input, std::runtime_error
// when the inputs hold no scan of the robot, io::FileError naming an output that cannot be
// written. Undecodable payloads are skipped and counted.
RecordingRunResult run_recording(
    const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out_dir,
    const RobotNodeOptions& options,
    const std::function<void(double, const slam::FastSlamStats&)>& progress = {},
    const std::atomic<bool>* stop = nullptr);

}  // namespace sensornet::robot_node

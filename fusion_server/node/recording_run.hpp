#pragma once
// fusion_server over recordings (MCAP, no DDS): the sensors' local maps, scans, motion and
// status and the robot's map (server.robot_id) from one or more files in log-time order
// through FusionDriver, the live node's logic, clocked by log time (s since the first
// message): registrations stepped at server.step_rate_hz and the global map at its rate in
// recording time, between messages too (as the live loop ticks while nothing arrives). What
// the live node would have published goes into DIR/fusion.mcap, stamped and logged at the
// recording time it fell due, or at the log time of the message that changed it.
//
// Same input, same bytes: no output depends on the wall clock or on threads (the global
// search's partitions are fixed, not per thread).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sensornet/fusion_server/fusion_driver.hpp"
#include "sensornet/fusion_server/fusion_server_options.hpp"
#include "sensornet/recording/recording_reader.hpp"

namespace sensornet::fusion_server {

struct RecordingRunResult {
  recording::PlaybackStats playback;
  std::size_t sensors = 0;
  std::size_t locked = 0;
  uint64_t registrations = 0;
  uint64_t rejected_inputs = 0;
  std::map<std::string, uint64_t> published;  // topic -> messages written to fusion.mcap
  double wall_time_s = 0.0;
  bool interrupted = false;  // *stop was set before the recordings' end
};

// Writes options.server.output_dir (global.pgm/.yaml/.png, estimates.csv, fusion.mcap) and
// the state in options.server.state_dir; neither is read first (no resuming). Each output
// is written whole or not at all (fusion.mcap under a temporary name until it is closed;
// sensornet/io/atomic_file.hpp). `progress` (fraction of the recordings' span, one-line
// status) is called now and then. When *stop turns true the run ends after the message at
// hand, as if the recordings ended there. Throws mcap::Error naming the file and the offset
// for a damaged input, std::runtime_error naming an output that could not be written;
// undecodable payloads are skipped and counted.
RecordingRunResult run_recording(
    const std::vector<std::filesystem::path>& inputs, const FusionServerOptions& options,
    const std::function<void(double, const std::string&)>& progress = {},
    const std::atomic<bool>* stop = nullptr);

// estimates.csv: sensor_id,state,x,y,theta,fit_score,overlap, one row per known sensor in id
// order, numbers as %.17g (exact: bit-identity is checkable from the text); x, y, theta empty
// for a sensor with no estimate. A sensor the map joining placed is written as published: at
// its joint pose, the reason ending "joint pose: N submap matches".
std::string estimates_csv(const FusionDriver& driver);

}  // namespace sensornet::fusion_server

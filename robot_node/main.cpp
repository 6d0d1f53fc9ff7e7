// robot_node: grid FastSLAM on odometry + lidar.
//   offline: robot_node --carmen FILE --out DIR [--particles N] [--config FILE]
//   offline: robot_node --input REC.mcap [--input MORE.mcap ...] --out DIR [--config FILE]
//            [--robot-id ID]     (the live node's logic over recordings, on their log time)
//   live:    robot_node --config FILE      (DDS: odometry and scans in; pose, path, map out)

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "live_node.hpp"
#include "offline_run.hpp"
#include "recording_run.hpp"
#include "robot_node_options.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/version.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  app::Shutdown shutdown;
  CLI::App cli{"sensornet robot_node: grid FastSLAM (Rao-Blackwellized particle filter)"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::filesystem::path carmen;
  std::vector<std::filesystem::path> inputs;
  std::string robot_id;
  std::filesystem::path out = "robot_node_out";
  std::filesystem::path config_file;
  std::optional<int> particles;
  std::optional<uint64_t> seed;
  std::optional<unsigned> threads;
  std::string log_level;
  bool quiet = false;
  bool progress_shown = false;  // the progress line is open: end it before an error
  cli.add_option("--carmen", carmen, "run offline over this CARMEN log (.log or .log.gz)")
      ->check(CLI::ExistingFile);
  auto* input =
      cli.add_option("--input", inputs,
                     "run offline over this MCAP recording, as the live node would (repeatable: "
                     "files are merged in log-time order)")
          ->check(CLI::ExistingFile);
  input->excludes("--carmen");
  cli.add_option("--robot-id", robot_id, "whose odometry to use (overrides live.robot_id)");
  cli.add_option("--out", out, "offline output directory");
  cli.add_option("--config", config_file, "YAML configuration (see deploy/config/robot.yaml)")
      ->check(CLI::ExistingFile);
  cli.add_option("--particles", particles, "number of particles (overrides slam.particles)")
      ->check(CLI::Range(1, 10000));
  cli.add_option("--seed", seed, "random seed: same seed, same result (overrides slam.seed)");
  cli.add_option("--threads", threads, "worker threads, 0: one per core (overrides slam.threads)");
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  cli.add_flag("--quiet", quiet, "no progress bar");
  CLI11_PARSE(cli, argc, argv);

  robot_node::RobotNodeOptions node_options;
  try {
    if (!config_file.empty()) node_options = robot_node::load_robot_node_options(config_file);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "robot_node: %s\n", e.what());
    return 2;
  }
  slam::FastSlamOptions& options = node_options.slam;
  if (particles) options.particles = *particles;
  if (seed) options.seed = *seed;
  if (threads) options.threads = *threads;
  if (!robot_id.empty()) node_options.live.robot_id = robot_id;
  try {
    app::setup_logging("robot_node", log_level.empty() ? node_options.log_level : log_level);
    auto progress = [&](double f, const slam::FastSlamStats& s) {
      if (quiet) return;
      progress_shown = true;
      std::fprintf(stderr, "\r%5.1f %%  scans %llu  steps %llu  resamplings %llu  Neff %.1f   ",
                   100.0 * f, static_cast<unsigned long long>(s.scans),
                   static_cast<unsigned long long>(s.steps),
                   static_cast<unsigned long long>(s.resamplings), s.last_neff);
    };
    if (!inputs.empty()) {
      const auto r = robot_node::run_recording(inputs, out, node_options, progress);
      if (!quiet) std::fprintf(stderr, "\n");
      spdlog::info(
          "{} messages ({} undecodable), {} scans ({} dropped), {} steps, {} resamplings; "
          "{:.2f} s wall, {:.2f} s CPU, {:.0f} MB peak; wrote {}",
          r.playback.messages, r.playback.undecodable, r.stats.scans, r.scans_dropped,
          r.stats.steps, r.stats.resamplings, r.wall_time_s, r.cpu_time_s, r.peak_rss_mb,
          out.string());
      return 0;
    }
    if (carmen.empty()) {
      if (config_file.empty()) {
        std::fprintf(stderr,
                     "robot_node: give --carmen FILE or --input REC.mcap (offline), or --config "
                     "FILE (live)\n");
        return 2;
      }
      std::atomic<bool> stop{false};
      shutdown.on_request([&] { stop = true; });
      robot_node::LiveNode node(node_options);
      node.run(stop);
      return 0;
    }
    const auto r = robot_node::run_offline(carmen, out, options, progress);
    if (!quiet) std::fprintf(stderr, "\n");
    spdlog::info(
        "{} scans, {} steps, {} resamplings, {} match failures; {:.2f} s wall, {:.2f} s CPU, "
        "{:.0f} MB peak; wrote {}",
        r.stats.scans, r.stats.steps, r.stats.resamplings, r.stats.match_failures, r.wall_time_s,
        r.cpu_time_s, r.peak_rss_mb, out.string());
    return 0;
  } catch (const std::exception& e) {
    if (progress_shown) std::fprintf(stderr, "\n");
    spdlog::critical("{}", e.what());
    return 1;
  }
}

// robot_node: grid FastSLAM on odometry + lidar.
//   offline: robot_node --carmen FILE --out DIR [--particles N] [--config FILE]
//   offline: robot_node --input REC.mcap [--input MORE.mcap ...] --out DIR [--config FILE]
//            [--robot-id ID]     (the live node's logic over recordings, on their log time)
//   live:    robot_node --config FILE      (DDS: odometry and scans in; pose, path, map out)
// Exit codes: 0 done (the live node: also when stopped by SIGINT/SIGTERM); 1 a failure, an
// output that could not be written among them; 2 a bad config or command line; 130/143 an
// offline run stopped by SIGINT/SIGTERM, after writing the outputs of what it had read.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "live_node.hpp"
#include "offline_run.hpp"
#include "recording_run.hpp"
#include "sensornet/app/run_node.hpp"
#include "sensornet/app/teardown_watchdog.hpp"
#include "sensornet/robot_node/robot_node_options.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  std::filesystem::path carmen;
  std::vector<std::filesystem::path> inputs;
  std::string robot_id;
  std::filesystem::path out = "robot_node_out";
  bool have_config = false;  // the live node (neither --carmen nor --input) needs one
  std::optional<int> particles;
  std::optional<uint64_t> seed;
  std::optional<unsigned> threads;
  std::optional<bool> backend;
  bool quiet = false;
  robot_node::RobotNodeOptions node_options;

  app::NodeSpec spec{
      .name = "robot_node",
      .description =
          "sensornet robot_node: grid FastSLAM (Rao-Blackwellized particle filter)\n"
          "Exit codes: 0 done; 1 a failure (an output that cannot be written among them, named "
          "with the reason); 2 a bad config or command line; 130/143 an offline run stopped by "
          "SIGINT/SIGTERM, after writing the outputs of the scans so far (the live node exits "
          "0 on them)",
      .config_help = "YAML configuration (see deploy/config/robot.yaml)",
      .config_required = false,
      .log_level_help = "trace, debug, info, warn, error",
      .print_errors = false,
  };
  spec.add_options = [&](CLI::App& cli, const app::SharedOptions& shared) {
    cli.add_option("--carmen", carmen, "run offline over this CARMEN log (.log or .log.gz)")
        ->check(CLI::ExistingFile);
    auto* input =
        cli.add_option("--input", inputs,
                       "run offline over this MCAP recording, as the live node would (repeatable: "
                       "files are merged in log-time order)")
            ->check(CLI::ExistingFile);
    input->excludes("--carmen");
    cli.add_option("--robot-id", robot_id, "whose odometry to use (overrides live.robot_id)");
    cli.add_option("--out", out,
                   "offline output directory: trajectory.txt, map.pgm/.yaml/.png, stats.json; "
                   "with the back end also graph.g2o (its pose graph)");
    shared.config();
    cli.add_option("--particles", particles, "number of particles (overrides slam.particles)")
        ->check(CLI::Range(1, 10000));
    cli.add_option("--seed", seed, "random seed: same seed, same result (overrides slam.seed)");
    cli.add_option("--threads", threads,
                   "worker threads, 0: one per core (overrides slam.threads)");
    cli.add_option("--backend", backend,
                   "on/off: the submap pose graph with loop closure behind FastSLAM (overrides "
                   "backend.enabled)");
    shared.log_level();
    cli.add_flag("--quiet", quiet, "no progress bar");
  };
  spec.load = [&](const std::filesystem::path& config_file) {
    if (!config_file.empty()) node_options = robot_node::load_robot_node_options(config_file);
    have_config = !config_file.empty();
    slam::FastSlamOptions& options = node_options.slam;
    if (particles) options.particles = *particles;
    if (seed) options.seed = *seed;
    if (threads) options.threads = *threads;
    if (backend) node_options.backend.enabled = *backend;
    if (!robot_id.empty()) node_options.live.robot_id = robot_id;
    return app::NodeLogging{"robot_node", node_options.log_level};
  };
  spec.run = [&](app::NodeContext& context) {
    auto progress = [&](double f, const slam::FastSlamStats& s) {
      if (quiet) return;
      context.progress_line_open = true;
      std::fprintf(stderr, "\r%5.1f %%  scans %llu  steps %llu  resamplings %llu  Neff %.1f   ",
                   100.0 * f, static_cast<unsigned long long>(s.scans),
                   static_cast<unsigned long long>(s.steps),
                   static_cast<unsigned long long>(s.resamplings), s.last_neff);
    };
    // Ends an open progress line before the next log line.
    const auto end_progress = [&] {
      if (context.progress_line_open) std::fprintf(stderr, "\n");
      context.progress_line_open = false;
    };
    // A run stopped by a signal: what it wrote (`of` names the log's total scans, if known).
    const auto interrupted = [&](uint64_t scans, const std::string& of) {
      if (scans == 0) {
        spdlog::warn("interrupted by {} before the first scan: nothing written",
                     context.shutdown.signal_name());
      } else {
        spdlog::warn("interrupted by {}: wrote the outputs of the first {}{} scans to {}",
                     context.shutdown.signal_name(), scans, of, out.string());
      }
      return context.shutdown.exit_code();
    };
    if (!inputs.empty()) {
      const auto r = robot_node::run_recording(inputs, out, node_options, progress, &context.stop);
      end_progress();
      if (r.interrupted) return interrupted(r.stats.scans, "");
      spdlog::info(
          "{} messages ({} undecodable), {} scans ({} dropped), {} steps, {} resamplings; "
          "{:.2f} s wall, {:.2f} s CPU, {:.0f} MB peak; wrote {}",
          r.playback.messages, r.playback.undecodable, r.stats.scans, r.scans_dropped,
          r.stats.steps, r.stats.resamplings, r.wall_time_s, r.cpu_time_s, r.peak_rss_mb,
          out.string());
      return 0;
    }
    if (carmen.empty()) {
      if (!have_config) {
        throw app::NodeExit(2,
                            "give --carmen FILE or --input REC.mcap (offline), or --config "
                            "FILE (live)");
      }
      robot_node::LiveNode node(node_options);
      node.run(context.stop);
      app::exit_if_teardown_hangs("robot_node");  // before ~node
      return 0;
    }
    const auto r = robot_node::run_offline(carmen, out, node_options, progress, &context.stop);
    end_progress();
    if (r.interrupted) return interrupted(r.stats.scans, " of " + std::to_string(r.log_scans));
    spdlog::info(
        "{} scans, {} steps, {} resamplings, {} match failures; {:.2f} s wall, {:.2f} s CPU, "
        "{:.0f} MB peak; wrote {}",
        r.stats.scans, r.stats.steps, r.stats.resamplings, r.stats.match_failures, r.wall_time_s,
        r.cpu_time_s, r.peak_rss_mb, out.string());
    if (r.backend) {
      spdlog::info(
          "back end: {} graph nodes, {} submaps, {} loop closures ({} widened along a ridge; {} "
          "ambiguous and {} unrefined not added, {} outliers rejected), "
          "{} optimisations ({:.2f} s), {:.2f} s of loop-closure search",
          r.backend->nodes, r.backend->submaps, r.backend->closures_accepted,
          r.backend->closures_widened, r.backend->closures_ambiguous, r.backend->closures_unrefined,
          r.backend->closures_outliers, r.backend->optimizations, r.backend->optimization_seconds,
          r.backend->search_seconds);
    }
    return 0;
  };
  return app::run_node(argc, argv, spec);
}

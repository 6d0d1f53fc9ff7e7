// robot_node: grid FastSLAM on odometry + lidar.
//   offline: robot_node --carmen FILE --out DIR [--particles N] [--config FILE]
//   live:    robot_node --config FILE      (DDS: odometry and scans in; pose, path, map out)

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "offline_run.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/version.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  CLI::App cli{"sensornet robot_node: grid FastSLAM (Rao-Blackwellized particle filter)"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::filesystem::path carmen;
  std::filesystem::path out = "robot_node_out";
  slam::FastSlamOptions options;
  std::string log_level = "info";
  bool quiet = false;
  cli.add_option("--carmen", carmen, "run offline over this CARMEN log (.log or .log.gz)")
      ->check(CLI::ExistingFile);
  cli.add_option("--out", out, "offline output directory");
  cli.add_option("--particles", options.particles, "number of particles")->check(CLI::Range(1, 10000));
  cli.add_option("--seed", options.seed, "random seed (same seed, same result)");
  cli.add_option("--threads", options.threads, "worker threads (0: one per core)");
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  cli.add_flag("--quiet", quiet, "no progress bar");
  CLI11_PARSE(cli, argc, argv);

  try {
    app::setup_logging("robot_node", log_level);
    if (carmen.empty()) {
      std::fprintf(stderr, "robot_node: give --carmen FILE (live mode needs --config)\n");
      return 2;
    }
    auto progress = [&](double f, const slam::FastSlamStats& s) {
      if (quiet) return;
      std::fprintf(stderr, "\r%5.1f %%  scans %llu  steps %llu  resamplings %llu  Neff %.1f   ", 100.0 * f,
                   static_cast<unsigned long long>(s.scans), static_cast<unsigned long long>(s.steps),
                   static_cast<unsigned long long>(s.resamplings), s.last_neff);
    };
    const auto r = robot_node::run_offline(carmen, out, options, progress);
    if (!quiet) std::fprintf(stderr, "\n");
    spdlog::info("{} scans, {} steps, {} resamplings, {} match failures; {:.2f} s wall, {:.2f} s CPU, {:.0f} MB peak; wrote {}",
                 r.stats.scans, r.stats.steps, r.stats.resamplings, r.stats.match_failures, r.wall_time_s,
                 r.cpu_time_s, r.peak_rss_mb, out.string());
    return 0;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}

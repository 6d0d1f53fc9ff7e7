// fusion_server: finds every fixed sensor's pose in the robot's map (global search, then
// ICP, then a quality gate), joins all maps into one global map, publishes both.
//   fusion_server --config FILE [--state-dir DIR] [--out DIR] [--dds VENDOR] [--domain N]
//   fusion_server --input REC.mcap [--input MORE.mcap ...] --out DIR [--config FILE]
//                 [--state-dir DIR]   (the live node's logic over recordings, on log time)

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fusion_node.hpp"
#include "fusion_server_options.hpp"
#include "recording_run.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/version.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  app::Shutdown shutdown;
  CLI::App cli{"sensornet fusion_server: sensor poses from the robot's map, and the global map"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::filesystem::path config_file;
  std::filesystem::path state_dir;
  std::filesystem::path out;
  std::string log_level;
  std::optional<uint32_t> domain;
  std::string dds_override;
  std::vector<std::filesystem::path> inputs;
  bool quiet = false;
  cli.add_option("--config", config_file, "YAML configuration (see deploy/config/fusion.yaml)")
      ->check(CLI::ExistingFile);
  cli.add_option("--state-dir", state_dir,
                 "persist state here and resume from it (overrides server.state_dir)");
  cli.add_option("--out", out, "write global.pgm/.yaml/.png here (overrides server.output_dir)");
  cli.add_option("--dds", dds_override, "override dds.vendor: fastdds or cyclonedds")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  cli.add_option("--domain", domain, "DDS domain (overrides dds.domain)")
      ->check(CLI::Range(0, 232));
  cli.add_option("--input", inputs,
                 "run offline over this MCAP recording, as the live node would (repeatable: "
                 "files are merged in log-time order; no DDS). State in OUT/state unless "
                 "--state-dir")
      ->check(CLI::ExistingFile);
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  cli.add_flag("--quiet", quiet, "no progress line (offline)");
  CLI11_PARSE(cli, argc, argv);

  fusion_server::FusionServerOptions options;
  try {
    if (!config_file.empty()) options = fusion_server::load_fusion_server_options(config_file);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "fusion_server: %s\n", e.what());
    return 2;
  }
  if (!inputs.empty()) {
    // An offline run writes where it is told, never into the live server's state.
    if (out.empty()) {
      std::fprintf(stderr, "fusion_server: --input needs --out DIR\n");
      return 2;
    }
    options.server.state_dir = state_dir.empty() ? out / "state" : state_dir;
    options.server.output_dir = out;
    bool progress_shown = false;
    try {
      app::setup_logging("fusion_server", log_level.empty() ? options.log_level : log_level);
      auto progress = [&](double f, const std::string& line) {
        if (quiet) return;
        progress_shown = true;
        std::fprintf(stderr, "\r%5.1f %%  %s   ", 100.0 * f, line.c_str());
      };
      const auto r = fusion_server::run_recording(inputs, options, progress);
      if (progress_shown) std::fprintf(stderr, "\n");
      spdlog::info(
          "{} messages ({} undecodable, {} rejected); {} of {} sensors locked, {} "
          "registrations; {:.2f} s wall; wrote {}",
          r.playback.messages, r.playback.undecodable, r.rejected_inputs, r.locked, r.sensors,
          r.registrations, r.wall_time_s, out.string());
      return 0;
    } catch (const std::exception& e) {
      if (progress_shown) std::fprintf(stderr, "\n");
      spdlog::critical("{}", e.what());
      return 1;
    }
  }
  if (!state_dir.empty()) options.server.state_dir = state_dir;
  if (!out.empty()) options.server.output_dir = out;
  if (domain) options.server.dds.domain = *domain;
  if (!dds_override.empty()) options.server.dds.vendor = dds_override;
  try {
    app::setup_logging("fusion_server", log_level.empty() ? options.log_level : log_level);
    std::atomic<bool> stop{false};
    shutdown.on_request([&] { stop = true; });
    fusion_server::FusionNode node(options);
    node.run(stop);
    return 0;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}

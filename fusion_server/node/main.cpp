// fusion_server: finds every fixed sensor's pose in the robot's map (global search, then
// ICP, then a quality gate), joins all maps into one global map, publishes both.
//   fusion_server --config FILE [--state-dir DIR] [--out DIR] [--dds VENDOR] [--domain N]
//   fusion_server --input REC.mcap [--input MORE.mcap ...] --out DIR [--config FILE]
//                 [--state-dir DIR]   (the live node's logic over recordings, on log time)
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

#include "fusion_node.hpp"
#include "recording_run.hpp"
#include "sensornet/app/run_node.hpp"
#include "sensornet/app/teardown_watchdog.hpp"
#include "sensornet/fusion_server/fusion_server_options.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  std::filesystem::path state_dir;
  std::filesystem::path out;
  std::optional<uint32_t> domain;
  std::string dds_override;
  std::vector<std::filesystem::path> inputs;
  bool quiet = false;
  fusion_server::FusionServerOptions options;

  app::NodeSpec spec{
      .name = "fusion_server",
      .description =
          "sensornet fusion_server: sensor poses from the robot's map, and the global map\n"
          "Exit codes: 0 done; 1 a failure (an output that cannot be written among them, named "
          "with the reason); 2 a bad config or command line; 130/143 a run over recordings "
          "stopped by SIGINT/SIGTERM, after writing the outputs of the messages so far (the "
          "live node exits 0 on them)",
      .config_help = "YAML configuration (see deploy/config/fusion.yaml)",
      .config_required = false,
      .log_level_help = "trace, debug, info, warn, error",
      .print_errors = false,
  };
  spec.add_options = [&](CLI::App& cli, const app::SharedOptions& shared) {
    shared.config();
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
    shared.log_level();
    cli.add_flag("--quiet", quiet, "no progress line (offline)");
  };
  spec.load = [&](const std::filesystem::path& config_file) {
    if (!config_file.empty()) options = fusion_server::load_fusion_server_options(config_file);
    if (!inputs.empty()) {
      // An offline run writes where it is told, never into the live server's state.
      if (out.empty()) throw app::NodeExit(2, "--input needs --out DIR");
      options.server.state_dir = state_dir.empty() ? out / "state" : state_dir;
      options.server.output_dir = out;
    } else {
      if (!state_dir.empty()) options.server.state_dir = state_dir;
      if (!out.empty()) options.server.output_dir = out;
      if (domain) options.server.dds.domain = *domain;
      if (!dds_override.empty()) options.server.dds.vendor = dds_override;
    }
    return app::NodeLogging{"fusion_server", options.log_level};
  };
  spec.run = [&](app::NodeContext& context) {
    if (!inputs.empty()) {
      auto progress = [&](double f, const std::string& line) {
        if (quiet) return;
        context.progress_line_open = true;
        std::fprintf(stderr, "\r%5.1f %%  %s   ", 100.0 * f, line.c_str());
      };
      const auto r = fusion_server::run_recording(inputs, options, progress, &context.stop);
      if (context.progress_line_open) std::fprintf(stderr, "\n");
      context.progress_line_open = false;
      if (r.interrupted) {
        spdlog::warn("interrupted by {}: wrote the outputs of the first {} messages to {}",
                     context.shutdown.signal_name(), r.playback.messages, out.string());
        return context.shutdown.exit_code();
      }
      spdlog::info(
          "{} messages ({} undecodable, {} rejected); {} of {} sensors locked, {} "
          "registrations; {:.2f} s wall; wrote {}",
          r.playback.messages, r.playback.undecodable, r.rejected_inputs, r.locked, r.sensors,
          r.registrations, r.wall_time_s, out.string());
      return 0;
    }
    fusion_server::FusionNode node(options);
    node.run(context.stop);
    app::exit_if_teardown_hangs("fusion_server");  // before ~node
    return 0;
  };
  return app::run_node(argc, argv, spec);
}

#include "sensornet/app/run_node.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <utility>

#include "sensornet/app/logging.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/version.hpp"

namespace sensornet::app {

int run_node(int argc, char** argv, const NodeSpec& spec) {
  Shutdown shutdown;  // first, before any thread starts
  CLI::App cli{spec.description};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::filesystem::path config_file;
  std::string log_level;
  bool have_config = false;
  bool have_log_level = false;
  const SharedOptions shared{[&] {
                               if (std::exchange(have_config, true)) return;
                               auto* config =
                                   cli.add_option("--config", config_file, spec.config_help);
                               if (spec.config_required) {
                                 config->required();
                               } else {
                                 config->check(CLI::ExistingFile);
                               }
                             },
                             [&] {
                               if (std::exchange(have_log_level, true)) return;
                               cli.add_option("--log-level", log_level, spec.log_level_help);
                             }};
  if (spec.add_options) spec.add_options(cli, shared);
  shared.config();
  shared.log_level();
  CLI11_PARSE(cli, argc, argv);

  std::atomic<bool> stop{false};
  shutdown.on_request([&] { stop = true; });
  if (shutdown.requested()) stop = true;  // a signal that came before the callback was there
  NodeContext context{stop, shutdown};
  const auto fail = [&](const char* what) {
    if (context.progress_line_open) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "%s: %s\n", spec.name.c_str(), what);
  };
  try {
    const NodeLogging logging = spec.load(config_file);
    setup_logging(logging.name, log_level.empty() ? logging.level : log_level);
    return spec.run(context);
  } catch (const NodeExit& e) {
    fail(e.what());
    return e.code();
  } catch (const config::ConfigError& e) {
    fail(e.what());
    return 2;
  } catch (const std::exception& e) {
    if (context.progress_line_open) std::fprintf(stderr, "\n");
    context.progress_line_open = false;
    spdlog::critical("{}", e.what());
    if (spec.print_errors) std::fprintf(stderr, "%s: %s\n", spec.name.c_str(), e.what());
    return 1;
  }
}

}  // namespace sensornet::app

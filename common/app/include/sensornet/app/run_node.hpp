#pragma once
// The main() every node shares: signals (Shutdown), the command line (--help, --version,
// --config, --log-level and the node's own options), loading the config, logging, and
// the exit codes:
//   0  done;  2  a bad config or command line (ConfigError, or NodeExit{2, ...});
//   1  anything else that went wrong (logged as critical), an output file that cannot be
//      written among them;  CLI11's own on a parse error;
//   130 / 143  an offline run stopped by SIGINT / SIGTERM (Shutdown::exit_code(): run
//      returns it after writing what it has); a live node stopped by them returns 0.
//
//   int main(int argc, char** argv) {
//     app::NodeSpec spec{.name = "sensor_node", .description = "...", ...};
//     spec.add_options = [&](CLI::App& cli, const app::SharedOptions& shared) {
//       shared.config();
//       cli.add_option("--dds", vendor, "...");
//     };
//     spec.load = [&](const std::filesystem::path& file) {
//       options = load_sensor_node_options(file);
//       return app::NodeLogging{"sensor_node/" + options.node_id, options.log_level};
//     };
//     spec.run = [&](app::NodeContext& node) { SensorNode(options).run(node.stop); return 0; };
//     return app::run_node(argc, argv, spec);
//   }

#include <CLI/CLI.hpp>

#include <atomic>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include "sensornet/app/shutdown.hpp"

namespace sensornet::app {

// Thrown from NodeSpec::load or ::run to end with `code`, printing "<name>: <what>" on
// stderr (e.g. a combination of options that cannot run).
class NodeExit : public std::runtime_error {
 public:
  NodeExit(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

// The logger name and the configured log level (--log-level overrides it).
struct NodeLogging {
  std::string name;
  std::string level;
};

struct NodeContext {
  std::atomic<bool>& stop;  // set on SIGINT/SIGTERM
  Shutdown& shutdown;
  // A progress line is open on stderr: an error message first ends it.
  bool progress_line_open = false;
};

// Adds the shared --config and --log-level options where a node's add_options wants them
// listed in --help (each once; those it does not add come after its own).
struct SharedOptions {
  std::function<void()> config;
  std::function<void()> log_level;
};

struct NodeSpec {
  std::string name;             // "sensor_node": starts every error line on stderr
  std::string description;      // the --help banner
  std::string config_help;      // --config's help text
  bool config_required = true;  // else optional, but the file must exist when given
  std::string log_level_help = "override log_level";
  // A failure that is not a ConfigError is also printed on stderr, not only logged.
  bool print_errors = true;
  // Adds the node's own options, and the shared ones in their place (SharedOptions).
  std::function<void(CLI::App&, const SharedOptions&)> add_options = nullptr;
  // Loads the config (an empty path when --config was not given and is optional).
  std::function<NodeLogging(const std::filesystem::path& config_file)> load = nullptr;
  // Runs the node, once logging is set up; returns the exit code.
  std::function<int(NodeContext&)> run = nullptr;
};

int run_node(int argc, char** argv, const NodeSpec& spec);

}  // namespace sensornet::app

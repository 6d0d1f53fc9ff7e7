// sensor_node: one per device. Reads its lidar (Hokuyo SCIP 2.0, simulation, or a
// log), keeps a local occupancy map in its own frame, notices motion in view, and
// publishes scans, its map, motion events and its health over DDS.
//   sensor_node --config deploy/config/sensor-sim.yaml

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>

#include "sensor_node.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/version.hpp"
#include "source_factory.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  app::Shutdown shutdown;
  CLI::App cli{"sensornet sensor_node: a fixed lidar unit's local map, motion and scans over DDS"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::filesystem::path config_file;
  std::string dds_override;
  std::string log_level;
  cli.add_option("--config", config_file, "YAML configuration (see deploy/config/sensor-*.yaml)")
      ->required();
  cli.add_option("--dds", dds_override, "override dds.vendor: fastdds or cyclonedds")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  cli.add_option("--log-level", log_level, "override log_level");
  CLI11_PARSE(cli, argc, argv);

  try {
    sensor_node::SensorNodeOptions options = sensor_node::load_sensor_node_options(config_file);
    if (!dds_override.empty()) options.dds.vendor = dds_override;
    app::setup_logging("sensor_node/" + options.node_id,
                       log_level.empty() ? options.log_level : log_level);
    std::atomic<bool> stop{false};
    shutdown.on_request([&] { stop = true; });
    sensor_node::SensorNode node(options, sensor_node::make_source(options));
    node.run(stop);
    return 0;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "sensor_node: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    std::fprintf(stderr, "sensor_node: %s\n", e.what());
    return 1;
  }
}

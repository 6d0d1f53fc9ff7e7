// sensor_node: one per device. Reads its lidar (Hokuyo SCIP 2.0, simulation, or a
// log), keeps a local occupancy map in its own frame, notices motion in view, and
// publishes scans, its map, motion events and its health over DDS.
//   sensor_node --config deploy/config/sensor-sim.yaml

#include <CLI/CLI.hpp>

#include "sensor_node.hpp"
#include "sensornet/app/run_node.hpp"
#include "sensornet/app/teardown_watchdog.hpp"
#include "source_factory.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  sensor_node::SensorNodeOptions options;
  std::string dds_override;
  app::NodeSpec spec{
      .name = "sensor_node",
      .description =
          "sensornet sensor_node: a fixed lidar unit's local map, motion and scans over DDS",
      .config_help = "YAML configuration (see deploy/config/sensor-*.yaml)",
  };
  spec.add_options = [&](CLI::App& cli, const app::SharedOptions& shared) {
    shared.config();
    cli.add_option("--dds", dds_override, "override dds.vendor: fastdds or cyclonedds")
        ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  };
  spec.load = [&](const std::filesystem::path& file) {
    options = sensor_node::load_sensor_node_options(file);
    if (!dds_override.empty()) options.dds.vendor = dds_override;
    return app::NodeLogging{"sensor_node/" + options.node_id, options.log_level};
  };
  spec.run = [&](app::NodeContext& context) {
    sensor_node::SensorNode node(options, sensor_node::make_source(options));
    node.run(context.stop);
    app::exit_if_teardown_hangs("sensor_node");  // before ~node
    return 0;
  };
  return app::run_node(argc, argv, spec);
}

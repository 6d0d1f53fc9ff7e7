// sensornet-sim-robot: a simulated mobile robot driving a ground-truth world, publishing
// noisy wheel odometry and lidar scans over DDS for robot_node.
//   sensornet-sim-robot --config deploy/config/sim-robot.yaml

#include <CLI/CLI.hpp>

#include "sensornet/app/run_node.hpp"
#include "sensornet/sim_robot/sim_robot_node.hpp"
#include "sensornet/sim_robot/sim_robot_options.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  sim_robot::SimRobotNodeOptions options;
  std::string dds_override;
  app::NodeSpec spec{
      .name = "sensornet-sim-robot",
      .description =
          "sensornet sensornet-sim-robot: a simulated robot's odometry and lidar scans over DDS",
      .config_help = "YAML configuration (see deploy/config/sim-robot.yaml)",
  };
  spec.add_options = [&](CLI::App& cli, const app::SharedOptions& shared) {
    shared.config();
    cli.add_option("--dds", dds_override, "override dds.vendor: fastdds or cyclonedds")
        ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  };
  spec.load = [&](const std::filesystem::path& file) {
    options = sim_robot::load_sim_robot_options(file);
    if (!dds_override.empty()) options.dds.vendor = dds_override;
    return app::NodeLogging{"sim_robot/" + options.robot_id, options.log_level};
  };
  spec.run = [&](app::NodeContext& context) {
    sim_robot::SimRobotNode node(options);
    node.run(context.stop);
    return 0;
  };
  return app::run_node(argc, argv, spec);
}

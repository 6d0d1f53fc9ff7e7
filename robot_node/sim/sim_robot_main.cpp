// sensornet-sim-robot: a simulated mobile robot driving a ground-truth world, publishing
// noisy wheel odometry and lidar scans over DDS for robot_node.
//   sensornet-sim-robot --config deploy/config/sim-robot.yaml

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>

#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/version.hpp"
#include "sim_robot_node.hpp"
#include "sim_robot_options.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  app::Shutdown shutdown;
  CLI::App cli{
      "sensornet sensornet-sim-robot: a simulated robot's odometry and lidar scans over DDS"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::filesystem::path config_file;
  std::string dds_override;
  std::string log_level;
  cli.add_option("--config", config_file, "YAML configuration (see deploy/config/sim-robot.yaml)")
      ->required();
  cli.add_option("--dds", dds_override, "override dds.vendor: fastdds or cyclonedds")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  cli.add_option("--log-level", log_level, "override log_level");
  CLI11_PARSE(cli, argc, argv);

  try {
    robot_sim::SimRobotNodeOptions options = robot_sim::load_sim_robot_options(config_file);
    if (!dds_override.empty()) options.dds.vendor = dds_override;
    app::setup_logging("sim_robot/" + options.robot_id,
                       log_level.empty() ? options.log_level : log_level);
    std::atomic<bool> stop{false};
    shutdown.on_request([&] { stop = true; });
    robot_sim::SimRobotNode node(options);
    node.run(stop);
    return 0;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "sensornet-sim-robot: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    std::fprintf(stderr, "sensornet-sim-robot: %s\n", e.what());
    return 1;
  }
}

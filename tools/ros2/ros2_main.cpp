// sensornet-ros2: sensornet seen by ROS 2 with nothing installed on the ROS side. Joins the
// DDS domain, reads every sensornet topic and publishes it as ROS 2 publishes such data
// (docs/ros2.md): `ros2 topic list` shows /map, /tf, /tf_static, /odom, /robot/path,
// /sensors/<id>/scan, ...; RViz2 draws them. Exit 0 on SIGINT/SIGTERM; 1 when it cannot join
// a domain (named); 2 bad arguments.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/ros2/ros2_facade.hpp"
#include "sensornet/version.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  app::Shutdown shutdown;
  CLI::App cli{
      "sensornet-ros2: publish sensornet's maps, scans, path, sensor poses, odometry and "
      "transforms as ROS 2 topics (rt/ names, ROS types and QoS), for ros2 topic and RViz2",
      "sensornet-ros2"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  app::DdsFlags dds;
  std::optional<uint32_t> ros_domain;
  ros2::FacadeOptions options;
  std::string log_level = "info";
  double stats_s = 10.0;
  dds.add_to(cli);
  cli.add_option("--ros-domain", ros_domain,
                 "DDS domain of the ROS 2 machines (ROS_DOMAIN_ID; default: --domain's)")
      ->check(CLI::Range(0, 232));
  cli.add_option("--base-frame", options.base_frame, "the robot's frame in /odom")
      ->capture_default_str();
  cli.add_option("--stats", stats_s, "s between statistics lines in the log (0: none)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  CLI11_PARSE(cli, argc, argv);
  app::setup_logging("sensornet-ros2", log_level);
  try {
    dds::Participant sensornet(dds.participant_options("sensornet-ros2"));
    std::unique_ptr<dds::Participant> other;
    if (ros_domain && *ros_domain != dds.domain) {
      auto o = dds.participant_options("sensornet-ros2");
      o.domain_id = *ros_domain;
      other = std::make_unique<dds::Participant>(o);
    }
    ros2::Ros2Facade facade(sensornet, other ? *other : sensornet, options);
    const uint32_t domain = ros_domain.value_or(dds.domain);
    // One line on stdout for scripts: where ROS 2 sees it.
    std::printf("ros2: publishing on domain %u (ROS_DOMAIN_ID=%u)\n", domain, domain);
    std::fflush(stdout);
    auto next_stats = std::chrono::steady_clock::now();
    while (!shutdown.requested()) {
      facade.spin_once(std::chrono::milliseconds(50));
      if (stats_s > 0.0 && std::chrono::steady_clock::now() >= next_stats) {
        next_stats += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(stats_s));
        spdlog::info("{} samples read, {} ROS 2 messages on {} topics, {} DDS samples lost",
                     facade.samples(), facade.published(), facade.topics().size(),
                     facade.dropped());
      }
    }
    spdlog::info("stopped by {}", shutdown.signal_name());
    std::printf("ros2: %llu samples, %llu messages on %zu topics\n",
                static_cast<unsigned long long>(facade.samples()),
                static_cast<unsigned long long>(facade.published()), facade.topics().size());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

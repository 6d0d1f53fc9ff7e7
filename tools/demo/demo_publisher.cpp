// The smoke demo's publisher: a fake sensor that sends scans, its map and its
// status. It waits for a subscriber, publishes --scans scans at 10 Hz, then waits
// until the subscriber acknowledged the map and exits.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/dds/participant.hpp"
#include "sensornet/version.hpp"

namespace {

using namespace std::chrono_literals;
using namespace sensornet;

// A URG-04LX-like scan of a round room of radius 3 m seen from off-centre.
LaserScan make_scan(const std::string& id, int seq) {
  LaserScan s;
  s.header = {Time::now(), id + "_laser"};
  s.sensor_id = id;
  s.angle_increment = static_cast<float>(2 * M_PI / 1024);
  s.angle_min = -341 * s.angle_increment;
  s.scan_time = 0.1F;
  s.range_min = 0.02F;
  s.range_max = 5.6F;
  s.ranges.resize(683);
  for (std::size_t i = 0; i < s.ranges.size(); ++i) {
    const double a = double{s.angle_min} + static_cast<double>(i) * double{s.angle_increment};
    const double ox = 1.0;  // sensor 1 m from the centre: ray/circle intersection
    const double b = ox * std::cos(a);
    s.ranges[i] = static_cast<float>(-b + std::sqrt(b * b - (ox * ox - 9.0)) + 0.001 * (seq % 3));
  }
  return s;
}

OccupancyGrid make_map(const std::string& id) {
  OccupancyGrid m;
  m.header = {Time::now(), id};
  m.map_id = id;
  m.resolution = 0.05;
  m.width = m.height = 140;
  m.origin = {-3.5, -3.5, 0.0};
  m.data.resize(std::size_t{m.width} * m.height);
  for (uint32_t y = 0; y < m.height; ++y) {
    for (uint32_t x = 0; x < m.width; ++x) {
      const double r = std::hypot((x + 0.5) * m.resolution - 3.5, (y + 0.5) * m.resolution - 3.5);
      m.data[y * m.width + x] = r < 2.95 ? 0 : (r < 3.05 ? 100 : -1);
    }
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  app::Shutdown shutdown;
  CLI::App cli{"sensornet smoke demo: publishes scans, a map and status like a sensor"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  app::DdsFlags dds_flags;
  dds_flags.add_to(cli);
  std::string id = "demo_sensor";
  int scans = 30;
  double wait_s = 30;
  std::string log_level = "info";
  cli.add_option("--id", id, "sensor id");
  cli.add_option("--scans", scans, "scans to publish")->check(CLI::PositiveNumber);
  cli.add_option("--wait", wait_s, "seconds to wait for a subscriber")->check(CLI::PositiveNumber);
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  CLI11_PARSE(cli, argc, argv);

  try {
    app::setup_logging("demo_publisher", log_level);
    dds::Participant participant(dds_flags.participant_options("demo_publisher"));
    auto scan_writer = participant.create_writer(topics::kSensorScan);
    auto map_writer = participant.create_writer(topics::kSensorMap);
    auto status_writer = participant.create_writer(topics::kStatus);
    spdlog::info("on {} domain {}: waiting for a subscriber", dds::to_string(participant.vendor()),
                 participant.options().domain_id);
    const auto wait = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(wait_s));
    if (!scan_writer.wait_for_matched(1, wait) || !map_writer.wait_for_matched(1, wait)) {
      spdlog::error("no subscriber matched within {} s", wait_s);
      return 1;
    }
    map_writer.write(make_map(id));
    spdlog::info("published map {} (140 x 140 cells)", id);
    // The subscriber's acknowledgement of the map also means it has discovered us:
    // scans (volatile, best effort) sent before that could be dropped unseen.
    if (!map_writer.wait_for_acks(wait)) spdlog::warn("map not acknowledged yet; sending scans");
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < scans && !shutdown.requested(); ++i) {
      scan_writer.write(make_scan(id, i));
      if (i % 10 == 0) {
        NodeStatus st{
            {Time::now(), ""},
            id,
            "sensor",
            kVersion,
            std::string(dds::to_string(participant.vendor())),
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
            HealthLevel::kOk,
            {{"scans", static_cast<uint64_t>(i)}},
            ""};
        status_writer.write(st);
      }
      std::this_thread::sleep_until(start + (i + 1) * 100ms);  // the device's 10 Hz
    }
    spdlog::info("published {} scans", scans);
    if (!map_writer.wait_for_acks(10s)) spdlog::warn("map not acknowledged by every subscriber");
    return 0;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}

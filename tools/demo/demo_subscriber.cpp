// The smoke demo's subscriber: prints the scans, map and status it receives, and
// exits once it has the map and --scans scans (0 when so, 1 on timeout).

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/dds/participant.hpp"
#include "sensornet/version.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  using namespace std::chrono_literals;
  app::Shutdown shutdown;
  CLI::App cli{"sensornet smoke demo: prints the scans, map and status it receives"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  app::DdsFlags dds_flags;
  dds_flags.add_to(cli);
  int want_scans = 20;
  double timeout_s = 60;
  std::string log_level = "info";
  cli.add_option("--scans", want_scans, "scans to receive before exiting")
      ->check(CLI::PositiveNumber);
  cli.add_option("--timeout", timeout_s, "give up after this many seconds")
      ->check(CLI::PositiveNumber);
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  CLI11_PARSE(cli, argc, argv);

  try {
    app::setup_logging("demo_subscriber", log_level);
    dds::Participant participant(dds_flags.participant_options("demo_subscriber"));
    shutdown.on_request([&] { participant.wake(); });
    auto scans = participant.create_reader(topics::kSensorScan);
    auto maps = participant.create_reader(topics::kSensorMap);
    auto status = participant.create_reader(topics::kStatus);
    int scan_count = 0;
    bool have_map = false;
    scans.on_sample([&](const dds::Sample<LaserScan>& s) {
      ++scan_count;
      const auto [lo, hi] = std::minmax_element(s.data.ranges.begin(), s.data.ranges.end());
      if (scan_count % 5 == 1) {
        spdlog::info(
            "scan #{} from {}: {} beams, ranges {:.3f}..{:.3f} m, latency {:.2f} ms", scan_count,
            s.data.sensor_id, s.data.ranges.size(), *lo, *hi,
            static_cast<double>(s.info.reception_timestamp_ns - s.info.source_timestamp_ns) * 1e-6);
      }
    });
    maps.on_sample([&](const dds::Sample<OccupancyGrid>& m) {
      const auto occupied = std::count(m.data.data.begin(), m.data.data.end(), int8_t{100});
      const auto freec = std::count(m.data.data.begin(), m.data.data.end(), int8_t{0});
      spdlog::info("map {}: {} x {} cells at {} m, {} occupied, {} free", m.data.map_id,
                   m.data.width, m.data.height, m.data.resolution, occupied, freec);
      have_map = true;
    });
    status.on_sample([&](const dds::Sample<NodeStatus>& s) {
      spdlog::info("status of {} ({} on {}): {}, up {:.1f} s", s.data.node_id, s.data.role,
                   s.data.vendor, to_string(s.data.health), s.data.uptime_s);
    });
    spdlog::info("on {} domain {}: waiting for data", dds::to_string(participant.vendor()),
                 participant.options().domain_id);
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(timeout_s));
    while (!shutdown.requested() && !(have_map && scan_count >= want_scans) &&
           std::chrono::steady_clock::now() < deadline) {
      participant.spin_once(200ms);
    }
    spdlog::info("received {} scans and {} map", scan_count, have_map ? "the" : "no");
    return have_map && scan_count >= want_scans ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}

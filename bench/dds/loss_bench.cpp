// Delivery latency of a sensor's local map (240 x 240 cells, 58 kB, latched-state QoS) from
// one process to another, for one vendor pair and one datagram limit. The loss itself is
// the network's: bench/dds/loss_bench.sh runs this in a network namespace whose link drops
// a share of the packets, for 0, 5, 10 and 20 %, and prints the table.
//
//   sensornet-dds-loss-bench --writer fastdds --reader cyclonedds [--max-message B] [--maps N]
//   sensornet-dds-loss-bench --role reader ...   (the other process, started by the first)
//
// Latency is one way: the writer stamps each map with CLOCK_MONOTONIC, which both processes
// of one host share, and the reader subtracts it from its own on arrival. A map that a newer
// one replaced before it arrived (keep last 1, as fusion_server reads them) is not delivered.

#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "sensornet/version.hpp"

namespace sensornet::bench {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
const Topic<OccupancyGrid> kMaps{"sensornet/bench/local_map", dds::QosProfile::kLatchedState};

int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

struct Config {
  std::string writer = "fastdds";
  std::string reader = "fastdds";
  uint32_t domain = 0;
  uint32_t max_message = 0;  // 0: derived from the path MTU
  int maps = 10;
  int period_ms = 1000;
};

dds::ParticipantOptions options(const std::string& vendor, const Config& c, const char* name) {
  // Loopback, in the script's namespace: there it has Ethernet's MTU and the lossy qdisc.
  dds::ParticipantOptions o = testing::loopback_options(dds::parse_vendor(vendor), c.domain, name);
  o.transport.shared_memory = false;
  o.transport.max_message_bytes = c.max_message;
  return o;
}

// Prints "latency_us" per map as it arrives, until stdin closes.
int run_reader(const Config& c) {
  dds::Participant p(options(c.reader, c, "loss_reader"));
  auto reader = p.create_reader(kMaps);
  std::printf("ready\n");
  std::fflush(stdout);
  pollfd in{STDIN_FILENO, POLLIN, 0};
  while (::poll(&in, 1, 0) == 0) {
    reader.wait(50ms);
    for (auto& s : reader.take()) {
      const int64_t sent = s.data.header.stamp.nanoseconds();
      std::printf("%lld\n", static_cast<long long>((monotonic_ns() - sent) / 1000));
    }
    std::fflush(stdout);
  }
  return 0;
}

int run_writer(const Config& c, const std::string& self) {
  dds::Participant p(options(c.writer, c, "loss_writer"));
  auto writer = p.create_writer(kMaps);
  testing::ChildOptions co;
  testing::ChildProcess reader(
      {self, "--role", "reader", "--writer", c.writer, "--reader", c.reader, "--domain",
       std::to_string(c.domain), "--max-message", std::to_string(c.max_message)},
      co);
  if (reader.read_line() != "ready" || !writer.wait_for_matched(1, 60s)) {
    std::fprintf(stderr, "loss bench: the reader did not come up\n");
    return 1;
  }
  OccupancyGrid map;
  map.map_id = "bench";
  map.width = 240;
  map.height = 240;
  map.resolution = 0.05F;
  map.data.assign(std::size_t{map.width} * map.height, 0);
  for (int i = 0; i < c.maps; ++i) {
    for (std::size_t k = 0; k < map.data.size(); k += 97) map.data[k] = static_cast<int8_t>(i);
    map.header.stamp = Time::from_nanoseconds(monotonic_ns());
    writer.write(map);
    std::this_thread::sleep_for(std::chrono::milliseconds(c.period_ms));  // a sensor's pace
  }
  writer.wait_for_acks(10s);
  ::close(reader.stdin_fd());
  std::vector<double> ms;
  for (std::string line = reader.read_line(); !line.empty(); line = reader.read_line())
    ms.push_back(std::stod(line) / 1000.0);
  reader.wait();
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) {
    return ms.empty() ? -1.0
                      : ms[std::min(ms.size() - 1,
                                    static_cast<std::size_t>(q * static_cast<double>(ms.size())))];
  };
  // One line for the script: delivered sent p50 p90 max (ms).
  std::printf("delivered %zu sent %d p50 %.2f p90 %.2f max %.2f\n", ms.size(), c.maps, at(0.5),
              at(0.9), ms.empty() ? -1.0 : ms.back());
  return 0;
}

}  // namespace
}  // namespace sensornet::bench

int main(int argc, char** argv) {
  using namespace sensornet;
  bench::Config c;
  std::string role = "writer";
  CLI::App cli{"Delivery latency of a 58 kB local map over the network it runs in"};
  cli.set_version_flag("--version", std::string("sensornet ") + std::string(kVersion));
  cli.add_option("--role", role, "writer (default: starts the reader) or reader");
  cli.add_option("--writer", c.writer, "vendor of the writer")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  cli.add_option("--reader", c.reader, "vendor of the reader")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  cli.add_option("--domain", c.domain, "DDS domain (default: a leased test domain)");
  cli.add_option("--max-message", c.max_message, "largest datagram, B (0: the path MTU's)");
  cli.add_option("--maps", c.maps, "maps sent")->check(CLI::PositiveNumber);
  cli.add_option("--period-ms", c.period_ms, "ms between maps")->check(CLI::PositiveNumber);
  CLI11_PARSE(cli, argc, argv);
  try {
    if (role == "reader") return bench::run_reader(c);
    std::optional<testing::DomainLease> lease;
    if (c.domain == 0) {
      lease.emplace();
      c.domain = lease->id();
    }
    return bench::run_writer(c, std::filesystem::read_symlink("/proc/self/exe").string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "loss bench: %s\n", e.what());
    return 1;
  }
}

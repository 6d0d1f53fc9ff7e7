// DDS layer latency and throughput between two processes, for every writer/reader
// vendor pair, next to Cyclone's own ddsperf measured in the same run.
//
//   sensornet-dds-bench [--quick]              the whole table (driver)
//   sensornet-dds-bench --security [--quick]   the cost of DDS Security instead (below)
//   sensornet-dds-bench --role pong|sink       the other process (started by the driver)
//
// Latency is the round trip (ping -> pong -> ping) as ddsperf reports it, through
// the full application API (conversion, then the callback), for each way a reader can
// deliver: "spin", queued for the application's spinning thread (the nodes' way), and
// "vendor", the callback on the vendor's delivery thread (ReaderOptions::on_vendor_thread;
// ddsperf's own ping and pong answer from its delivery thread too). Throughput is what the
// reader receives while the writer publishes as fast as it can with the system's
// reliable-stream QoS.
//
// --security: the same measurements, spin delivery, for each same-vendor pair (secured Fast
// DDS <-> Cyclone does not interoperate: docs/security.md) in three modes measured in one
// run: off, auth (governance `protection: none`: authentication and access control, no data
// protection) and encrypt (`protection: encrypt`), as ratios against off. The driver makes
// two PKIs with sensornet-pki (two nodes of role bench, the domains it leases) and runs each
// vendor and mode in a process of its own (--role measure), with its pong/sink as ever:
// Cyclone takes the first participant's security for the whole process and crashed with
// secured and unsecured participants in one.

#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/fixtures.hpp"
#include "sensornet/testing/pki_identity.hpp"
#include "sensornet/testing/temp_dir.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "sensornet/version.hpp"

#ifndef SENSORNET_PKI
#define SENSORNET_PKI "sensornet-pki"
#endif

namespace sensornet::bench {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

template <class T>
struct BenchTopics {
  Topic<T> ping;
  Topic<T> pong;
  Topic<T> flood;
};
const BenchTopics<LaserScan> kScanTopics{
    {"sensornet/bench/scan_ping", dds::QosProfile::kReliableStream},
    {"sensornet/bench/scan_pong", dds::QosProfile::kReliableStream},
    {"sensornet/bench/scan_flood", dds::QosProfile::kReliableStream}};
const BenchTopics<OccupancyGrid> kMapTopics{
    {"sensornet/bench/map_ping", dds::QosProfile::kReliableStream},
    {"sensornet/bench/map_pong", dds::QosProfile::kReliableStream},
    {"sensornet/bench/map_flood", dds::QosProfile::kReliableStream}};

bool stdin_closed_or_line(std::chrono::milliseconds timeout) {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  return ::poll(&p, 1, static_cast<int>(timeout.count())) > 0;
}

// `security_folder`: a sensornet-pki node folder (--security); empty: no security.
dds::ParticipantOptions options(dds::Vendor vendor, uint32_t domain, const char* name,
                                const std::string& security_folder = {}) {
  dds::ParticipantOptions o = testing::loopback_options(vendor, domain, name);
  if (!security_folder.empty()) o.security = dds::security_from_folder(security_folder);
  return o;
}

LaserScan scan_payload() { return testing::make_fixture<LaserScan>("bench"); }
OccupancyGrid map_payload() {
  return testing::make_fixture<OccupancyGrid>("bench", {.grid_width = 1000, .grid_height = 1000});
}

// --- the other process -------------------------------------------------------------

template <class T>
int run_pong(dds::Participant& p, const BenchTopics<T>& t, bool on_vendor_thread) {
  auto reader = p.create_reader(t.ping, {.on_vendor_thread = on_vendor_thread});
  auto writer = p.create_writer(t.pong);
  reader.on_sample([&](const dds::Sample<T>& s) { writer.write(s.data); });
  std::printf("ready\n");
  std::fflush(stdout);
  while (!stdin_closed_or_line(0ms)) p.spin_once(50ms);
  return 0;
}

template <class T>
int run_sink(dds::Participant& p, const BenchTopics<T>& t, bool on_vendor_thread) {
  auto reader =
      p.create_reader(t.flood, {.queue_capacity = 100, .on_vendor_thread = on_vendor_thread});
  std::mutex mutex;  // the vendor may deliver on more than one thread
  uint64_t count = 0;
  int64_t first = 0;
  int64_t last = 0;
  reader.on_sample([&](const dds::Sample<T>& s) {
    std::lock_guard lock(mutex);
    if (count++ == 0) first = s.info.reception_timestamp_ns;
    last = s.info.reception_timestamp_ns;
  });
  std::printf("ready\n");
  std::fflush(stdout);
  while (!stdin_closed_or_line(0ms)) p.spin_once(50ms);
  std::lock_guard lock(mutex);
  std::printf("%llu %lld %lld\n", static_cast<unsigned long long>(count),
              static_cast<long long>(first), static_cast<long long>(last));
  std::fflush(stdout);
  return 0;
}

// --- the driver ----------------------------------------------------------------------

struct Latency {
  double median_us = 0;
  double p99_us = 0;
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  return v[i];
}

// ddsperf's way: each pong's callback, on the vendor's thread, times it and sends the next
// ping; the driver's thread only waits for the end.
template <class T>
std::vector<double> ping_from_callback(dds::Writer<T>& writer, dds::Reader<T>& reader, T& payload,
                                       int warmup, int rounds) {
  std::vector<double> rtts;
  rtts.reserve(static_cast<std::size_t>(rounds));
  std::mutex mutex;
  std::condition_variable done;
  std::atomic<int> next{0};
  std::atomic<Clock::rep> sent{0};  // when the ping now out was written
  auto elapsed_us = [&] {
    const Clock::time_point t{Clock::duration(sent.load())};
    return std::chrono::duration<double, std::micro>(Clock::now() - t).count();
  };
  reader.on_sample([&](const dds::Sample<T>& s) {
    if (s.data.header.stamp.sec != next.load()) return;  // a repeat of the first ping
    const double dt = elapsed_us();
    if (next.load() >= warmup) rtts.push_back(dt);
    if (next.load() + 1 == warmup + rounds) {
      std::lock_guard lock(mutex);
      next.store(warmup + rounds);
      done.notify_all();
      return;
    }
    payload.header.stamp.sec = next.load() + 1;
    sent.store(Clock::now().time_since_epoch().count());
    next.fetch_add(1);
    writer.write(payload);
  });
  payload.header.stamp.sec = 0;
  sent.store(Clock::now().time_since_epoch().count());
  writer.write(payload);
  std::unique_lock lock(mutex);
  for (int seen = -1; next.load() < warmup + rounds; seen = next.load()) {
    if (!done.wait_for(lock, 5s, [&] { return next.load() == warmup + rounds; }) &&
        next.load() == seen) {
      reader.on_sample({});
      throw std::runtime_error("ping: no pong within 5 s");
    }
  }
  reader.on_sample({});
  return rtts;
}

template <class T>
Latency ping(dds::Participant& p, const BenchTopics<T>& t, T payload, int rounds,
             bool on_vendor_thread) {
  auto writer = p.create_writer(t.ping);
  auto reader = p.create_reader(t.pong, {.on_vendor_thread = on_vendor_thread});
  if (!writer.wait_for_matched(1, 30s) || !reader.wait_for_matched(1, 30s)) {
    throw std::runtime_error("ping: pong process did not match");
  }
  // Until the pong process has discovered us too, pings may be dropped (volatile
  // data before mutual discovery): repeat the first one until it comes back.
  payload.header.stamp.sec = -1;
  const auto first_deadline = Clock::now() + 30s;
  for (bool answered = false; !answered;) {
    if (Clock::now() > first_deadline) throw std::runtime_error("ping: no first pong in 30 s");
    writer.write(payload);
    if (reader.wait(200ms)) {
      for (const auto& s : reader.take()) answered = answered || s.data.header.stamp.sec == -1;
    }
  }
  std::vector<double> rtts;
  const int warmup = std::max(5, rounds / 10);
  if (on_vendor_thread) {
    rtts = ping_from_callback(writer, reader, payload, warmup, rounds);
    return {percentile(rtts, 0.5), percentile(rtts, 0.99)};
  }
  for (int i = 0; i < warmup + rounds; ++i) {
    payload.header.stamp.sec = i;
    const auto t0 = Clock::now();
    writer.write(payload);
    for (bool got = false; !got;) {
      if (!reader.wait(5s)) throw std::runtime_error("ping: no pong within 5 s");
      for (const auto& s : reader.take()) got = got || s.data.header.stamp.sec == i;
    }
    const auto dt = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (i >= warmup) rtts.push_back(dt);
  }
  return {percentile(rtts, 0.5), percentile(rtts, 0.99)};
}

struct Throughput {
  double samples_per_s = 0;
  double mbit_per_s = 0;
};

template <class T>
Throughput flood(dds::Participant& p, const BenchTopics<T>& t, const T& payload,
                 std::size_t payload_bytes, testing::ChildProcess& sink, double seconds) {
  auto writer = p.create_writer(t.flood);
  if (!writer.wait_for_matched(1, 30s)) throw std::runtime_error("flood: sink did not match");
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(seconds));
  while (Clock::now() < end) writer.write(payload);
  writer.wait_for_acks(10s);
  (void)::write(sink.stdin_fd(), "stop\n", 5);
  unsigned long long count = 0;
  long long first = 0;
  long long last = 0;
  std::istringstream line(sink.read_line());
  line >> count >> first >> last;
  if (count < 2 || last <= first) return {};
  const double span = static_cast<double>(last - first) * 1e-9;
  const double rate = static_cast<double>(count - 1) / span;
  return {rate, rate * static_cast<double>(payload_bytes) * 8e-6};
}

// ddsperf, the baseline: the same payload size, loopback, same machine, same run.
std::string cyclone_loopback_uri() {
  return "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto"
         "</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>";
}

std::string run_capture(const std::vector<std::string>& argv) {
  testing::ChildProcess child(argv);
  std::string out = child.read_all();
  child.wait();
  return out;
}

Latency ddsperf_latency(uint32_t domain, std::size_t size, int seconds) {
  const std::string d = std::to_string(domain);
  const std::string dur = std::to_string(seconds);
  testing::ChildProcess pong(
      {"/usr/bin/ddsperf", "-i", d, "-D", std::to_string(seconds + 2), "pong"});
  const std::string out =
      run_capture({"/usr/bin/ddsperf", "-i", d, "-D", dur, "ping", "size", std::to_string(size)});
  // e.g. "size 2800 mean 17.8us min 10.7us 50% 17.6us 90% 18.5us 99% 30.0us max ..."
  const std::regex re(R"(50% ([0-9.]+)us 90% [0-9.]+us 99% ([0-9.]+)us)");
  Latency best{};
  for (auto it = std::sregex_iterator(out.begin(), out.end(), re); it != std::sregex_iterator();
       ++it) {
    best = {std::stod((*it)[1]), std::stod((*it)[2])};  // the last full second
  }
  return best;
}

Throughput ddsperf_throughput(uint32_t domain, std::size_t size, int seconds) {
  const std::string d = std::to_string(domain);
  testing::ChildProcess pub({"/usr/bin/ddsperf", "-i", d, "-D", std::to_string(seconds + 1), "pub",
                             "size", std::to_string(size)});
  const std::string out =
      run_capture({"/usr/bin/ddsperf", "-i", d, "-D", std::to_string(seconds), "sub"});
  // e.g. "size 1048576 total 1198 lost 0 delta 427 lost 0 rate 0.43 kS/s 3582.94 Mb/s"
  const std::regex re(R"(rate ([0-9.]+) kS/s ([0-9.]+) Mb/s)");
  Throughput best{};
  for (auto it = std::sregex_iterator(out.begin(), out.end(), re); it != std::sregex_iterator();
       ++it) {
    best = {std::stod((*it)[1]) * 1e3, std::stod((*it)[2])};
  }
  return best;
}

std::size_t scan_bytes(const LaserScan& s) {  // XCDR1 size, within a few bytes
  return 4 + 8 + 4 + s.header.frame_id.size() + 1 + 4 + s.sensor_id.size() + 1 + 24 + 4 +
         4 * s.ranges.size() + 4 + 4 * s.intensities.size();
}
std::size_t map_bytes(const OccupancyGrid& m) {
  return 4 + 8 + 4 + m.header.frame_id.size() + 1 + 4 + m.map_id.size() + 1 + 8 + 8 + 24 + 4 +
         m.data.size();
}

struct Row {
  std::string payload;
  std::string pair;
  std::string delivery;  // spin or vendor (the reader's callback thread)
  Latency lat;
  Throughput thr;
};

// --security: where a measurement runs (domains the permissions name) and both sides'
// identities (empty folders: security off).
struct Placement {
  uint32_t ping_domain = 0;
  uint32_t flood_domain = 0;
  std::string self_folder;  // the driver side's node folder
  std::string peer_folder;  // the pong/sink's
};

// A leased domain, or the placement's.
class Domain {
 public:
  explicit Domain(std::optional<uint32_t> fixed) {
    if (fixed) {
      id_ = *fixed;
    } else {
      lease_.emplace();
      id_ = lease_->id();
    }
  }
  uint32_t id() const { return id_; }

 private:
  std::optional<testing::DomainLease> lease_;
  uint32_t id_ = 0;
};

template <class T>
Row measure(const std::string& self, const std::string& payload_name, const BenchTopics<T>& topics,
            const T& payload, std::size_t bytes, dds::Vendor writer_v, dds::Vendor reader_v,
            int rounds, double seconds, bool on_vendor_thread,
            const Placement* placement = nullptr) {
  Row row{payload_name,
          std::string(dds::to_string(writer_v)) + " -> " + std::string(dds::to_string(reader_v)),
          on_vendor_thread ? "vendor" : "spin",
          {},
          {}};
  auto peer = [&](const char* role, uint32_t domain) {
    std::vector<std::string> argv = {self,
                                     "--role",
                                     role,
                                     "--vendor",
                                     std::string(dds::to_string(reader_v)),
                                     "--domain",
                                     std::to_string(domain),
                                     "--payload",
                                     payload_name};
    if (on_vendor_thread) argv.emplace_back("--on-vendor-thread");
    if (placement && !placement->peer_folder.empty()) {
      argv.emplace_back("--security-folder");
      argv.push_back(placement->peer_folder);
    }
    return argv;
  };
  const std::string self_folder = placement ? placement->self_folder : std::string();
  auto fixed = [&](uint32_t Placement::*domain) {
    return placement ? std::optional<uint32_t>(placement->*domain) : std::nullopt;
  };
  {
    const Domain domain(fixed(&Placement::ping_domain));
    testing::ChildProcess pong(peer("pong", domain.id()));
    if (pong.read_line() != "ready") throw std::runtime_error("pong process failed to start");
    dds::Participant p(options(writer_v, domain.id(), "bench_ping", self_folder));
    row.lat = ping(p, topics, payload, rounds, on_vendor_thread);
    // A clean end (a killed Fast DDS process leaves its shared memory behind).
    (void)::write(pong.stdin_fd(), "stop\n", 5);
    pong.wait();
  }
  {
    const Domain domain(fixed(&Placement::flood_domain));
    testing::ChildProcess sink(peer("sink", domain.id()));
    if (sink.read_line() != "ready") throw std::runtime_error("sink process failed to start");
    dds::Participant p(options(writer_v, domain.id(), "bench_flood", self_folder));
    row.thr = flood(p, topics, payload, bytes, sink, seconds);
    sink.wait();
  }
  return row;
}

struct Rounds {
  int scan_rounds;
  int map_rounds;
  double seconds;
};
Rounds rounds_for(bool quick) { return quick ? Rounds{50, 5, 0.5} : Rounds{2000, 100, 3.0}; }

int run_driver(const std::string& self, bool quick) {
  const auto [scan_rounds, map_rounds, seconds] = rounds_for(quick);
  const int perf_seconds = quick ? 2 : 5;
  ::setenv("CYCLONEDDS_URI", cyclone_loopback_uri().c_str(), 1);

  const LaserScan scan = scan_payload();
  const OccupancyGrid map = map_payload();
  const std::size_t sb = scan_bytes(scan);
  const std::size_t mb = map_bytes(map);
  std::vector<Row> rows;
  const std::array<std::pair<dds::Vendor, dds::Vendor>, 4> pairs{
      {{dds::Vendor::kFastDds, dds::Vendor::kFastDds},
       {dds::Vendor::kFastDds, dds::Vendor::kCycloneDds},
       {dds::Vendor::kCycloneDds, dds::Vendor::kFastDds},
       {dds::Vendor::kCycloneDds, dds::Vendor::kCycloneDds}}};
  for (const auto& [w, r] : pairs) {
    std::fprintf(stderr, "measuring %s -> %s ...\n", std::string(dds::to_string(w)).c_str(),
                 std::string(dds::to_string(r)).c_str());
    for (bool vendor_thread : {false, true}) {
      rows.push_back(
          measure(self, "scan", kScanTopics, scan, sb, w, r, scan_rounds, seconds, vendor_thread));
      rows.push_back(
          measure(self, "map", kMapTopics, map, mb, w, r, map_rounds, seconds, vendor_thread));
    }
  }
  std::fprintf(stderr, "measuring ddsperf baseline ...\n");
  Row base_scan{"scan", "ddsperf (cyclone)", "vendor", {}, {}};
  Row base_map{"map", "ddsperf (cyclone)", "vendor", {}, {}};
  {
    testing::DomainLease d;
    base_scan.lat = ddsperf_latency(d.id(), sb, perf_seconds);
  }
  {
    testing::DomainLease d;
    base_scan.thr = ddsperf_throughput(d.id(), sb, perf_seconds);
  }
  {
    testing::DomainLease d;
    base_map.lat = ddsperf_latency(d.id(), mb, perf_seconds);
  }
  {
    testing::DomainLease d;
    base_map.thr = ddsperf_throughput(d.id(), mb, perf_seconds);
  }

  std::printf("payload sizes: scan %zu B (683 beams), map %zu B (1000 x 1000 cells)\n", sb, mb);
  std::printf("%-6s %-24s %-8s %11s %11s %9s %12s %10s %9s\n", "data", "writer -> reader",
              "delivery", "RTT p50 us", "RTT p99 us", "p50/base", "samples/s", "Mbit/s",
              "thr/base");
  auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  auto print = [&](const Row& row, const Row& base) {
    std::printf("%-6s %-24s %-8s %11.1f %11.1f %8.2fx %12.0f %10.1f %8.2fx\n", row.payload.c_str(),
                row.pair.c_str(), row.delivery.c_str(), row.lat.median_us, row.lat.p99_us,
                ratio(row.lat.median_us, base.lat.median_us), row.thr.samples_per_s,
                row.thr.mbit_per_s, ratio(row.thr.samples_per_s, base.thr.samples_per_s));
  };
  for (const auto& row : rows) print(row, row.payload == "scan" ? base_scan : base_map);
  print(base_scan, base_scan);
  print(base_map, base_map);
  return 0;
}

// --- --security ----------------------------------------------------------------------

// The modes, in the order measured and printed; the governance protection of each.
struct SecurityMode {
  const char* name;
  const char* protection;  // nullptr: no security
};
constexpr std::array<SecurityMode, 3> kSecurityModes{
    {{"off", nullptr}, {"auth", "none"}, {"encrypt", "encrypt"}}};

// One vendor and mode (--role measure): the scan and map rows, spin delivery, one line each:
// "row PAYLOAD P50 P99 SAMPLES_PER_S MBIT_PER_S".
int run_measure(const std::string& self, dds::Vendor vendor, const Placement& placement,
                bool quick) {
  const auto [scan_rounds, map_rounds, seconds] = rounds_for(quick);
  const LaserScan scan = scan_payload();
  const OccupancyGrid map = map_payload();
  const std::array<Row, 2> rows{measure(self, "scan", kScanTopics, scan, scan_bytes(scan), vendor,
                                        vendor, scan_rounds, seconds, false, &placement),
                                measure(self, "map", kMapTopics, map, map_bytes(map), vendor,
                                        vendor, map_rounds, seconds, false, &placement)};
  for (const auto& r : rows) {
    std::printf("row %s %.3f %.3f %.3f %.3f\n", r.payload.c_str(), r.lat.median_us, r.lat.p99_us,
                r.thr.samples_per_s, r.thr.mbit_per_s);
  }
  std::fflush(stdout);
  return 0;
}

// `sensornet-pki init` of two bench nodes for `domains` with `protection`: the PKI's folder.
std::filesystem::path make_pki(const std::string& pki_tool, const std::filesystem::path& dir,
                               const char* protection, const std::vector<uint32_t>& domains) {
  std::string yaml = "deployment: sensornet-dds-bench\ndomain: [";
  for (std::size_t i = 0; i < domains.size(); ++i)
    yaml += (i ? ", " : "") + std::to_string(domains[i]);
  yaml += std::string("]\nprotection: ") + protection +
          "\nnodes:\n  - {name: bench_a, role: bench}\n  - {name: bench_b, role: bench}\n";
  return testing::make_pki(pki_tool, dir / protection, yaml);
}

struct SecurityRow {
  std::string payload;
  dds::Vendor vendor = dds::Vendor::kFastDds;
  std::string mode;
  Latency lat;
  Throughput thr;
  std::string error;  // the mode failed: why
};

int run_security_driver(const std::string& self, const std::string& pki_tool, bool quick) {
  ::setenv("CYCLONEDDS_URI", cyclone_loopback_uri().c_str(), 1);
  // Held for the whole run: the permissions name the domains.
  const testing::DomainLease ping_domain;
  const testing::DomainLease flood_domain;
  const testing::TempDir dir("sensornet-dds-bench");
  std::fprintf(stderr, "making the PKIs (sensornet-pki, domains %u and %u) ...\n", ping_domain.id(),
               flood_domain.id());
  std::vector<std::pair<std::string, std::filesystem::path>> pkis;  // mode -> PKI
  for (const auto& m : kSecurityModes) {
    if (m.protection != nullptr) {
      pkis.emplace_back(m.name, make_pki(pki_tool, dir.path(), m.protection,
                                         {ping_domain.id(), flood_domain.id()}));
    }
  }
  std::vector<SecurityRow> rows;
  for (const dds::Vendor v : {dds::Vendor::kFastDds, dds::Vendor::kCycloneDds}) {
    const std::string vendor(dds::to_string(v));
    for (const auto& m : kSecurityModes) {
      std::fprintf(stderr, "measuring %s -> %s, security %s ...\n", vendor.c_str(), vendor.c_str(),
                   m.name);
      std::vector<std::string> argv = {self,
                                       "--role",
                                       "measure",
                                       "--vendor",
                                       vendor,
                                       "--ping-domain",
                                       std::to_string(ping_domain.id()),
                                       "--flood-domain",
                                       std::to_string(flood_domain.id())};
      if (quick) argv.emplace_back("--quick");
      for (const auto& [mode, pki] : pkis) {
        if (mode != m.name) continue;
        for (const auto& [flag, node] : {std::pair{"--security-folder", "bench_a"},
                                         std::pair{"--peer-security-folder", "bench_b"}}) {
          argv.emplace_back(flag);
          argv.push_back((pki / "nodes" / node).string());
        }
      }
      testing::ChildProcess child(argv);
      std::vector<SecurityRow> got;
      for (std::string line = child.read_line(); !line.empty(); line = child.read_line()) {
        std::istringstream in(line);
        std::string tag;
        SecurityRow r{{}, v, m.name, {}, {}, {}};
        in >> tag >> r.payload >> r.lat.median_us >> r.lat.p99_us >> r.thr.samples_per_s >>
            r.thr.mbit_per_s;
        if (tag == "row" && in) got.push_back(r);
      }
      const int rc = child.wait();
      for (const char* payload : {"scan", "map"}) {
        auto it = std::find_if(got.begin(), got.end(),
                               [&](const SecurityRow& r) { return r.payload == payload; });
        if (it != got.end()) {
          rows.push_back(*it);
        } else {
          rows.push_back({payload, v, m.name, {}, {}, "failed (exit " + std::to_string(rc) + ")"});
        }
      }
    }
  }

  std::printf(
      "DDS Security cost, same-vendor pairs, spin delivery: off, auth (authentication + "
      "access control, protection: none), encrypt (protection: encrypt)\n");
  std::printf("payload sizes: scan %zu B (683 beams), map %zu B (1000 x 1000 cells)\n",
              scan_bytes(scan_payload()), map_bytes(map_payload()));
  std::printf("%-6s %-24s %-8s %11s %11s %8s %12s %10s %8s\n", "data", "writer -> reader",
              "security", "RTT p50 us", "RTT p99 us", "p50/off", "samples/s", "Mbit/s", "thr/off");
  auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  for (const char* payload : {"scan", "map"}) {
    for (const auto& r : rows) {
      if (r.payload != payload) continue;
      const std::string pair =
          std::string(dds::to_string(r.vendor)) + " -> " + std::string(dds::to_string(r.vendor));
      if (!r.error.empty()) {
        std::printf("%-6s %-24s %-8s %s\n", r.payload.c_str(), pair.c_str(), r.mode.c_str(),
                    r.error.c_str());
        continue;
      }
      auto off = std::find_if(rows.begin(), rows.end(), [&](const SecurityRow& o) {
        return o.payload == r.payload && o.vendor == r.vendor && o.mode == "off";
      });
      const SecurityRow none{};  // off failed: no ratios (0.00x)
      const SecurityRow& base = off != rows.end() && off->error.empty() ? *off : none;
      std::printf("%-6s %-24s %-8s %11.1f %11.1f %7.2fx %12.0f %10.1f %7.2fx\n", r.payload.c_str(),
                  pair.c_str(), r.mode.c_str(), r.lat.median_us, r.lat.p99_us,
                  ratio(r.lat.median_us, base.lat.median_us), r.thr.samples_per_s, r.thr.mbit_per_s,
                  ratio(r.thr.samples_per_s, base.thr.samples_per_s));
    }
  }
  const bool all =
      std::all_of(rows.begin(), rows.end(), [](const SecurityRow& r) { return r.error.empty(); });
  return all ? 0 : 1;
}

}  // namespace
}  // namespace sensornet::bench

int main(int argc, char** argv) {
  using namespace sensornet;
  CLI::App cli{"sensornet DDS benchmark: latency and throughput per vendor pair, vs ddsperf"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::string role = "driver";
  std::string vendor = "fastdds";
  std::string payload = "scan";
  uint32_t domain = 0;
  bool quick = false;
  bool on_vendor_thread = false;
  bool security = false;
  std::string pki_tool = SENSORNET_PKI;
  bench::Placement placement;
  cli.add_option("--role", role,
                 "driver (default), or pong/sink (the other process), measure (--security: one "
                 "vendor and mode)")
      ->check(CLI::IsMember({"driver", "pong", "sink", "measure"}));
  cli.add_option("--vendor", vendor, "vendor of the pong/sink process");
  cli.add_option("--domain", domain, "domain of the pong/sink process");
  cli.add_flag("--security", security,
               "the cost of DDS Security instead: off, auth and encrypt, same-vendor pairs");
  cli.add_option("--pki", pki_tool, "--security: the sensornet-pki binary")->capture_default_str();
  cli.add_option("--security-folder", placement.self_folder,
                 "this process's sensornet-pki node folder (pong/sink, measure)");
  cli.add_option("--peer-security-folder", placement.peer_folder,
                 "measure: the pong/sink's node folder");
  cli.add_option("--ping-domain", placement.ping_domain, "measure: the latency's domain");
  cli.add_option("--flood-domain", placement.flood_domain, "measure: the throughput's domain");
  cli.add_option("--payload", payload, "scan or map")->check(CLI::IsMember({"scan", "map"}));
  cli.add_flag("--quick", quick, "few rounds: checks that the benchmark runs");
  cli.add_flag("--on-vendor-thread", on_vendor_thread,
               "pong/sink: run the callback on the vendor's thread, not the spinning one");
  CLI11_PARSE(cli, argc, argv);
  try {
    char exe[4096] = {};
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    const std::string self = n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : argv[0];
    if (role == "driver") {
      return security ? bench::run_security_driver(self, pki_tool, quick)
                      : bench::run_driver(self, quick);
    }
    if (role == "measure") {
      return bench::run_measure(self, dds::parse_vendor(vendor), placement, quick);
    }
    dds::Participant p(
        bench::options(dds::parse_vendor(vendor), domain, "bench_peer", placement.self_folder));
    if (role == "pong") {
      return payload == "scan" ? bench::run_pong(p, bench::kScanTopics, on_vendor_thread)
                               : bench::run_pong(p, bench::kMapTopics, on_vendor_thread);
    }
    return payload == "scan" ? bench::run_sink(p, bench::kScanTopics, on_vendor_thread)
                             : bench::run_sink(p, bench::kMapTopics, on_vendor_thread);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sensornet-dds-bench: %s\n", e.what());
    return 1;
  }
}

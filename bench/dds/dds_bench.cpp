// DDS layer latency and throughput between two processes, for every writer/reader
// vendor pair, next to Cyclone's own ddsperf measured in the same run.
//
//   sensornet-dds-bench [--quick]          the whole table (driver)
//   sensornet-dds-bench --role pong|sink   the other process (started by the driver)
//
// Latency is the round trip (ping -> pong -> ping) as ddsperf reports it, through
// the full application API (conversion, then the callback), for each way a reader can
// deliver: "spin", queued for the application's spinning thread (the nodes' way), and
// "vendor", the callback on the vendor's delivery thread (ReaderOptions::on_vendor_thread;
// ddsperf's own ping and pong answer from its delivery thread too). Throughput is what the
// reader receives while the writer publishes as fast as it can with the system's
// reliable-stream QoS.

#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/fixtures.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "sensornet/version.hpp"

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

dds::ParticipantOptions options(dds::Vendor vendor, uint32_t domain, const char* name) {
  dds::ParticipantOptions o = testing::loopback_options(vendor, domain, name);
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
  for (bool answered = false; !answered;) {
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

template <class T>
Row measure(const std::string& self, const std::string& payload_name, const BenchTopics<T>& topics,
            const T& payload, std::size_t bytes, dds::Vendor writer_v, dds::Vendor reader_v,
            int rounds, double seconds, bool on_vendor_thread) {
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
    return argv;
  };
  {
    testing::DomainLease domain;
    testing::ChildProcess pong(peer("pong", domain.id()));
    if (pong.read_line() != "ready") throw std::runtime_error("pong process failed to start");
    dds::Participant p(options(writer_v, domain.id(), "bench_ping"));
    row.lat = ping(p, topics, payload, rounds, on_vendor_thread);
  }
  {
    testing::DomainLease domain;
    testing::ChildProcess sink(peer("sink", domain.id()));
    if (sink.read_line() != "ready") throw std::runtime_error("sink process failed to start");
    dds::Participant p(options(writer_v, domain.id(), "bench_flood"));
    row.thr = flood(p, topics, payload, bytes, sink, seconds);
  }
  return row;
}

int run_driver(const std::string& self, bool quick) {
  const int scan_rounds = quick ? 50 : 2000;
  const int map_rounds = quick ? 5 : 100;
  const double seconds = quick ? 0.5 : 3.0;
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
  cli.add_option("--role", role, "driver (default), or pong/sink (the other process)")
      ->check(CLI::IsMember({"driver", "pong", "sink"}));
  cli.add_option("--vendor", vendor, "vendor of the pong/sink process");
  cli.add_option("--domain", domain, "domain of the pong/sink process");
  cli.add_option("--payload", payload, "scan or map")->check(CLI::IsMember({"scan", "map"}));
  cli.add_flag("--quick", quick, "few rounds: checks that the benchmark runs");
  cli.add_flag("--on-vendor-thread", on_vendor_thread,
               "pong/sink: run the callback on the vendor's thread, not the spinning one");
  CLI11_PARSE(cli, argc, argv);
  try {
    if (role == "driver") {
      char self[4096] = {};
      const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
      return bench::run_driver(n > 0 ? std::string(self, static_cast<std::size_t>(n)) : argv[0],
                               quick);
    }
    dds::Participant p(bench::options(dds::parse_vendor(vendor), domain, "bench_peer"));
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

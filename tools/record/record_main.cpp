// sensornet-record: DDS traffic into MCAP (docs/mcap.md).
//   sensornet-record -o run.mcap                       every sensornet topic
//   sensornet-record -o run.mcap -t 'sensornet/sensor/*' -x '*/scan'
//   sensornet-record -o run --split-size 512 --compression lz4 --duration 60
// Stops on SIGINT/SIGTERM or after --duration; the file is always closed with its summary
// and indexes (a killed recorder leaves every flushed chunk readable: sensornet-replay and
// --input scan such a file, with a notice).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/record/recorder.hpp"
#include "sensornet/recording/recording_format.hpp"
#include "sensornet/version.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  using namespace std::chrono_literals;
  app::Shutdown shutdown;
  CLI::App cli{"sensornet-record: record sensornet's DDS topics into MCAP", "sensornet-record"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  record::RecorderOptions o;
  std::string output = "sensornet.mcap", compression = "zstd", log_level = "info";
  double split_mb = 0.0, split_s = 0.0, duration = 0.0, progress_s = 5.0;
  uint64_t chunk_kb = 1024;
  bool list = false, quiet = false;
  app::DdsFlags dds;
  cli.add_option("-o,--output", output, "MCAP file (with splits: the base of NAME_0.mcap, ...)")
      ->capture_default_str();
  cli.add_option("-t,--topic", o.topics, "topic or glob to record (repeatable; default: all)");
  cli.add_option("-x,--exclude", o.exclude, "topic or glob to leave out (repeatable)");
  cli.add_option("--compression", compression, "chunk compression: zstd, lz4 or none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))
      ->capture_default_str();
  cli.add_option("--chunk-size", chunk_kb, "target uncompressed chunk size, KiB")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  cli.add_option("--split-size", split_mb, "start a new file after this many MiB (0: never)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--split-duration", split_s, "start a new file after this many s (0: never)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--duration", duration, "stop after this many s (0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--flush-period", o.flush_period_s, "s between flushes to disk")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--progress", progress_s, "s between progress lines on stderr")
      ->check(CLI::PositiveNumber);
  cli.add_flag("--quiet", quiet, "no progress lines");
  cli.add_flag("--viz", o.viz,
               "also the ROS 2 / Foxglove visualisation channels: maps, scans, /tf, the robot's "
               "path, sensor poses and a scene (docs/foxglove.md)");
  cli.add_flag("--list-topics", list, "print the topics the selection records, and exit");
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  dds.add_to(cli);
  CLI11_PARSE(cli, argc, argv);
  app::setup_logging("sensornet-record", log_level);
  try {
    if (list) {
      for (const auto& t : record::select_topics(o.topics, o.exclude))
        std::printf("%s  %s  %s\n", t.name.c_str(), recording::schema_name(t.type).c_str(),
                    std::string(dds::to_string(t.profile)).c_str());
      return 0;
    }
    o.output = output;
    o.mcap.compression = mcap::parse_compression(compression);
    o.mcap.chunk_size = chunk_kb * 1024;
    o.split.max_bytes = static_cast<uint64_t>(split_mb * 1024.0 * 1024.0);
    o.split.max_duration_ns = static_cast<uint64_t>(split_s * 1e9);
    dds::Participant participant(dds.participant_options("sensornet-record"));
    record::Recorder recorder(participant, o);
    spdlog::info("recording {} topics on {} domain {} into {}", recorder.topics().size(),
                 dds::to_string(participant.vendor()), dds.domain, output);
    const auto start = std::chrono::steady_clock::now();
    auto next_progress = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(progress_s));
    while (!shutdown.requested()) {
      recorder.spin_once(100ms);
      const auto now = std::chrono::steady_clock::now();
      const double elapsed = std::chrono::duration<double>(now - start).count();
      if (duration > 0.0 && elapsed >= duration) break;
      if (!quiet && now >= next_progress) {
        next_progress = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(progress_s));
        std::fprintf(stderr, "record: %6.1f s, %llu messages, %d writers matched, %llu dropped\n",
                     elapsed, static_cast<unsigned long long>(recorder.messages()),
                     recorder.matched_writers(),
                     static_cast<unsigned long long>(recorder.dropped()));
      }
    }
    recorder.close();
    for (const auto& [topic, n] : recorder.counts()) spdlog::info("  {:<32} {:>8}", topic, n);
    for (const auto& f : recorder.files()) std::printf("recording: %s\n", f.string().c_str());
    std::size_t raw_topics = 0;
    for (const auto& [topic, n] : recorder.counts())
      raw_topics += recording::find_system_topic(topic) != nullptr;
    std::printf("recorded %llu messages on %zu topics (%llu dropped)\n",
                static_cast<unsigned long long>(recorder.messages()), raw_topics,
                static_cast<unsigned long long>(recorder.dropped()));
    if (o.viz)
      std::printf("and %llu visualisation messages on %zu channels (docs/foxglove.md)\n",
                  static_cast<unsigned long long>(recorder.viz_messages()),
                  recorder.counts().size() - raw_topics);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

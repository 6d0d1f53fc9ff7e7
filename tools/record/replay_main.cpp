// sensornet-replay: a recording back onto DDS with its recorded QoS (docs/mcap.md).
//   sensornet-replay run.mcap                        at the recorded pace
//   sensornet-replay run.mcap --speed 10 --start 30 --end 90
//   sensornet-replay run_0.mcap run_1.mcap --max -t 'sensornet/robot/*'
//   sensornet-replay run.mcap --remap sensornet/robot/map:=sensornet/robot/map_old --loop
// Transient-local samples (maps, estimates, status) recorded before --start are published
// first, so readers joining late get what the system held at that moment.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/record/replayer.hpp"
#include "sensornet/version.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  app::Shutdown shutdown;
  std::atomic<bool> stop{false};
  shutdown.on_request([&stop] { stop = true; });
  CLI::App cli{"sensornet-replay: publish a sensornet MCAP recording onto DDS", "sensornet-replay"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  record::ReplayOptions o;
  std::vector<std::string> files, remaps;
  std::string log_level = "info";
  bool max = false, quiet = false;
  double linger = 2.0;
  app::DdsFlags dds;
  cli.add_option("files", files, "MCAP files (several: merged in log-time order)")
      ->required()
      ->check(CLI::ExistingFile);
  cli.add_option("--speed", o.speed, "speed factor against the recorded pace")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_flag("--max", max, "as fast as possible (up to --max-rate)");
  cli.add_option("--max-rate", o.max_rate,
                 "with --max: at most this many messages/s, so best-effort readers keep up "
                 "(0: no limit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cli.add_flag("--loop", o.loop, "start over at the end (until SIGINT/SIGTERM)");
  cli.add_option("--start", o.start_s, "s into the recording to start at")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--end", o.end_s, "s into the recording to end at");
  cli.add_option("-t,--topic", o.topics, "topic or glob to replay (repeatable; default: all)");
  cli.add_option("-x,--exclude", o.exclude, "topic or glob to leave out (repeatable)");
  cli.add_option("--remap", remaps, "FROM:=TO: publish a recorded topic under another name");
  cli.add_option("--wait-for-readers", o.wait_for_readers,
                 "wait until this many readers match (all topics together) before playing")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--wait-timeout", o.wait_timeout_s, "s to wait for them")
      ->check(CLI::PositiveNumber);
  cli.add_option("--linger", linger,
                 "s to wait at the end for reliable readers to acknowledge everything")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cli.add_flag("--quiet", quiet, "no progress lines");
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  dds.add_to(cli);
  CLI11_PARSE(cli, argc, argv);
  app::setup_logging("sensornet-replay", log_level);
  try {
    for (const auto& f : files) o.files.emplace_back(f);
    for (const auto& r : remaps) o.remap.insert(record::parse_remap(r));
    if (max) o.speed = 0.0;
    if (quiet) o.progress_s = 0.0;
    dds::Participant participant(dds.participant_options("sensornet-replay"));
    record::Replayer replayer(participant, o);
    const auto stats = replayer.run(stop);
    if (linger > 0.0 && !replayer.wait_for_acks(linger))
      spdlog::warn("not every reliable reader acknowledged within {} s", linger);
    for (const auto& [topic, n] : stats.per_topic) spdlog::info("  {:<32} {:>8}", topic, n);
    std::printf("replayed %llu messages (%llu latched at the start, %llu undecodable skipped%s)\n",
                static_cast<unsigned long long>(stats.published),
                static_cast<unsigned long long>(stats.latched_at_start),
                static_cast<unsigned long long>(stats.undecodable),
                stats.scanned_files + stats.damaged_chunks == 0
                    ? ""
                    : (", " + std::to_string(stats.scanned_files) + " file(s) scanned, " +
                       std::to_string(stats.damaged_chunks) + " damaged chunk(s) skipped")
                          .c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

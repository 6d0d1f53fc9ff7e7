// sensornet-viz IN.mcap... -o OUT.mcap: a recording as Foxglove, Lichtblick and ROS 2 tools
// draw it. Every sensornet message of the inputs is copied as it is, and next to it, at its
// log time, the visualisation messages made from it (docs/foxglove.md: maps as
// nav_msgs/msg/OccupancyGrid, scans as sensor_msgs/msg/LaserScan, /tf, the robot's path, each
// sensor's estimate with its covariance, a SceneUpdate with every sensor's id and state).
// The output appears whole or not at all (written beside it, then renamed). Exit 0 done; 1 a
// failure (named); 2 bad arguments; 130/143 stopped by SIGINT/SIGTERM (nothing written).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/io/atomic_file.hpp"
#include "sensornet/recording/recording_format.hpp"
#include "sensornet/recording/recording_reader.hpp"
#include "sensornet/recording/recording_writer.hpp"
#include "sensornet/recording/topic_types.hpp"
#include "sensornet/version.hpp"
#include "sensornet/viz/viz_converter.hpp"

namespace {

namespace fs = std::filesystem;
using namespace sensornet;

}  // namespace

int main(int argc, char** argv) {
  app::Shutdown shutdown;
  std::atomic<bool> stop{false};
  shutdown.on_request([&] { stop.store(true); });
  CLI::App cli{
      "sensornet-viz: a recording with the ROS 2 / Foxglove visualisation channels added "
      "(docs/foxglove.md)\nExit codes: 0 done; 1 a failure, named; 2 bad arguments; 130/143 "
      "stopped by SIGINT/SIGTERM, nothing written"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::vector<fs::path> inputs;
  fs::path output;
  bool quiet = false;
  bool viz_only = false;
  std::string log_level = "info";
  cli.add_option("inputs", inputs, "recordings (MCAP), merged by log time")
      ->required()
      ->check(CLI::ExistingFile);
  cli.add_option("-o,--output", output, "the MCAP file to write")->required();
  cli.add_flag("--viz-only", viz_only, "write the visualisation channels alone");
  cli.add_flag("--quiet", quiet, "no progress line");
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  CLI11_PARSE(cli, argc, argv);
  app::setup_logging("sensornet-viz", log_level);
  try {
    recording::RecordingReader reader(inputs);
    recording::require_system_types(reader.channels());
    io::TemporaryPath file(output);
    recording::RecordingWriter writer(file.path());
    viz::VizConverter converter;
    const double span =
        static_cast<double>(std::max<uint64_t>(1, reader.end_time_ns() - reader.start_time_ns()));
    double next_progress = 0.0;
    bool progress_open = false;
    uint64_t made = 0;
    const recording::PlaybackStats stats =
        reader.play({}, [&](const recording::RecordedMessage& m) {
          if (stop.load()) return false;
          const std::string& topic = m.channel->topic;
          if (!viz_only) {
            const recording::TopicEntry* t = recording::find_system_topic(topic);
            writer.write_payload(topic, m.channel->type, t->profile, *m.payload, m.log_time_ns,
                                 m.publish_time_ns);
          }
          const auto out =
              std::visit([&](const auto& msg) { return converter.on(topic, msg); }, m.message);
          for (const viz::VizMessage& v : out) {
            writer.write_foreign(v.topic, {v.schema->name, viz::kRos2MsgEncoding, v.schema->text},
                                 viz::kCdrEncoding, v.bytes, m.log_time_ns, m.publish_time_ns);
            ++made;
          }
          const double f = static_cast<double>(m.log_time_ns - reader.start_time_ns()) / span;
          if (!quiet && f >= next_progress) {
            next_progress = f + 0.01;
            progress_open = true;
            std::fprintf(stderr, "\r%5.1f %%  %llu visualisation messages   ", 100.0 * f,
                         static_cast<unsigned long long>(made));
          }
          return true;
        });
    if (progress_open) std::fprintf(stderr, "\n");
    if (stop.load()) {
      spdlog::warn("interrupted by {}: nothing written", shutdown.signal_name());
      return shutdown.exit_code();  // the temporary goes with `file`
    }
    writer.close();
    file.commit();
    if (stats.undecodable > 0)
      spdlog::warn("{} undecodable message(s) skipped; the first: {}", stats.undecodable,
                   stats.first_error);
    spdlog::info("{} messages in, {} visualisation messages added; wrote {}", stats.messages, made,
                 output.string());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

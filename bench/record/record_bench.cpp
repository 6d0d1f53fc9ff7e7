// What sensornet-record spends on each sample beyond the vendor's delivery, against the
// MCAP writing alone, in one run (issue 15, part 1). The recorder today gets each sample as
// its application type, so it encodes it back to CDR before writing; on Cyclone the reader
// has just decoded it from the CDR the vendor received (common/dds/src/cyclone), on Fast DDS
// the vendor deserialised it into its generated type and the reader moved that into ours.
// A recorder handed the vendor's serialized payload would write the bytes as they came:
// "write only" here, the bound of that path. "decode + encode + write" is the work between
// the vendor's bytes and the file today (Cyclone's reader decode, the recorder's encode).
//
//   sensornet-record-bench [--seconds S] [--out DIR]
//
// Payloads: a scan (683 beams), a sensor's local map (240 x 240) and a robot map (1000 x
// 1000), each through the recorder's own RecordingWriter with zstd (its default) and with
// no compression. Rates are per second of this process's wall time, single-threaded;
// "codec us" is the decode + encode of one sample alone, "write us" one sample's writing.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sensornet/dds/topics.hpp"
#include "sensornet/dds/type_id.hpp"
#include "sensornet/messages/cdr.hpp"
#include "sensornet/recording/recording_writer.hpp"
#include "sensornet/testing/fixtures.hpp"
#include "sensornet/version.hpp"

namespace sensornet::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Rate {
  double messages_per_s = 0.0;
  double mbyte_per_s = 0.0;  // of CDR payload
};

// Runs `one` (one sample) until `seconds` have passed, into a fresh recording.
Rate measure(const std::filesystem::path& file, mcap::Compression compression, double seconds,
             std::size_t payload_bytes,
             const std::function<void(recording::RecordingWriter&, uint64_t)>& one) {
  std::filesystem::remove(file);
  mcap::WriterOptions options;
  options.compression = compression;
  recording::RecordingWriter writer(file, options);
  uint64_t n = 0;
  const auto start = Clock::now();
  const auto end =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (Clock::now() < end) {
    for (int i = 0; i < 16; ++i) one(writer, ++n);
  }
  writer.close();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  std::filesystem::remove(file);
  return {static_cast<double>(n) / elapsed,
          static_cast<double>(n) * static_cast<double>(payload_bytes) / elapsed / 1e6};
}

template <class T>
void run(const char* name, const Topic<T>& topic, const T& sample, double seconds,
         const std::filesystem::path& dir) {
  const std::vector<uint8_t> bytes = cdr::encode(sample);
  const auto type = dds::TypeTraits<T>::kId;
  for (auto compression : {mcap::Compression::kZstd, mcap::Compression::kNone}) {
    const auto file = dir / "record-bench.mcap";
    const Rate bound = measure(file, compression, seconds, bytes.size(),
                               [&](recording::RecordingWriter& w, uint64_t t) {
                                 w.write_payload(topic.name, type, topic.qos, bytes, t, t);
                               });
    const Rate today = measure(file, compression, seconds, bytes.size(),
                               [&](recording::RecordingWriter& w, uint64_t t) {
                                 const T decoded = cdr::decode<T>(bytes);
                                 const auto again = cdr::encode(decoded);
                                 w.write_payload(topic.name, type, topic.qos, again, t, t);
                               });
    // The re-encoding alone, per sample: what a serialized path would save.
    uint64_t n = 0;
    std::size_t sink = 0;
    const auto start = Clock::now();
    const auto end = start + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(seconds / 2));
    while (Clock::now() < end) {
      for (int i = 0; i < 16; ++i, ++n) sink += cdr::encode(cdr::decode<T>(bytes)).size();
    }
    const double codec_us =
        1e6 * std::chrono::duration<double>(Clock::now() - start).count() / static_cast<double>(n);
    if (sink == 0) std::printf("(nothing encoded)\n");
    std::printf(
        "%-10s %9zu %-5s %14.0f %10.1f %14.0f %10.1f %8.2fx %10.2f %10.2f\n", name, bytes.size(),
        compression == mcap::Compression::kNone ? "none" : mcap::compression_name(compression),
        bound.messages_per_s, bound.mbyte_per_s, today.messages_per_s, today.mbyte_per_s,
        bound.messages_per_s > 0 ? today.messages_per_s / bound.messages_per_s : 0.0, codec_us,
        1e6 / bound.messages_per_s);
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace sensornet::bench

int main(int argc, char** argv) {
  using namespace sensornet;
  CLI::App cli{"sensornet recording throughput: re-encoding each sample vs writing its bytes"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  double seconds = 2.0;
  std::string out = std::filesystem::temp_directory_path().string();
  cli.add_option("--seconds", seconds, "seconds per measurement")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--out", out, "folder for the scratch recording")->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  const auto dir =
      std::filesystem::path(out) / ("sensornet-record-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::printf("%-10s %9s %-5s %14s %10s %14s %10s %9s %10s %10s\n", "payload", "bytes", "mcap",
              "write msg/s", "MB/s", "re-enc msg/s", "MB/s", "re/write", "codec us", "write us");
  const auto scan = testing::make_fixture<LaserScan>("bench");
  bench::run("scan", topics::kSensorScan, scan, seconds, dir);
  const auto local = testing::make_fixture<OccupancyGrid>("bench", {240, 240});
  bench::run("local_map", topics::kSensorMap, local, seconds, dir);
  const auto robot = testing::make_fixture<OccupancyGrid>("bench", {1000, 1000});
  bench::run("robot_map", topics::kRobotMap, robot, seconds, dir);
  std::filesystem::remove_all(dir);
  return 0;
}

// sensornet-info FILE [--recover]: what an MCAP recording holds.
//   topics, types (schema names), message encodings, counts, time span, rate, size, chunks
//   and their compression, from the file's summary (files without one, or whose footer or
//   summary is missing or damaged, are scanned: a notice, and every damaged chunk); then the
//   whole file is read through to verify its framing and every chunk's CRC (--quick: not).
//   --recover scans from the start instead and reports every complete message before the
//   first damage, and where (byte offset) and what the damage is.
// Exit 0 when the file is intact, 2 when it is damaged or not MCAP (the message names the file
// and the offset), 1 otherwise.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>
#include <string>

#include "sensornet/app/logging.hpp"
#include "sensornet/mcap/reader.hpp"
#include "sensornet/version.hpp"

namespace {

namespace mcap = sensornet::mcap;
constexpr int kDamaged = 2;

std::string human_bytes(std::uint64_t n) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  auto v = static_cast<double>(n);
  int u = 0;
  while (v >= 1024.0 && u < 4) {
    v /= 1024.0;
    ++u;
  }
  return u == 0 ? fmt::format("{} B", n) : fmt::format("{:.2f} {}", v, units[u]);
}

std::string stamp(mcap::Timestamp t) {
  return fmt::format("{}.{:09d} s", t / 1000000000u, t % 1000000000u);
}

struct Summary {
  mcap::Header header;
  std::map<std::uint16_t, mcap::Schema> schemas;
  std::map<std::uint16_t, mcap::Channel> channels;
  mcap::Statistics stats;
  std::map<std::string, std::uint32_t> compressions;
  std::uint64_t compressed = 0;
  std::uint64_t uncompressed = 0;
};

void print(const std::string& file, std::uint64_t size, const std::string& source,
           const Summary& s) {
  std::printf("file:        %s\n", file.c_str());
  std::printf("size:        %s (%llu bytes)\n", human_bytes(size).c_str(),
              static_cast<unsigned long long>(size));
  std::printf("source:      %s\n", source.c_str());
  std::printf("profile:     \"%s\", library \"%s\"\n", s.header.profile.c_str(),
              s.header.library.c_str());
  std::printf("messages:    %llu\n", static_cast<unsigned long long>(s.stats.message_count));
  std::string compression;
  for (const auto& [name, n] : s.compressions) {
    compression +=
        fmt::format("{}{} x{}", compression.empty() ? "" : ", ", name.empty() ? "none" : name, n);
  }
  std::printf("chunks:      %u%s%s\n", s.stats.chunk_count,
              compression.empty() ? "" : (" (" + compression + ")").c_str(),
              s.uncompressed == 0
                  ? ""
                  : fmt::format(", {} compressed from {} ({:.2f}x)", human_bytes(s.compressed),
                                human_bytes(s.uncompressed),
                                static_cast<double>(s.uncompressed) /
                                    static_cast<double>(std::max<std::uint64_t>(s.compressed, 1)))
                        .c_str());
  double duration = 0.0;
  if (s.stats.message_count > 0) {
    duration = static_cast<double>(s.stats.message_end_time - s.stats.message_start_time) * 1e-9;
    std::printf("start:       %s\n", stamp(s.stats.message_start_time).c_str());
    std::printf("end:         %s\n", stamp(s.stats.message_end_time).c_str());
    std::printf("duration:    %.3f s\n", duration);
    if (duration > 0) {
      std::printf("rate:        %.2f msg/s\n",
                  static_cast<double>(s.stats.message_count) / duration);
    }
  }
  std::printf("channels:    %zu\n", s.channels.size());
  for (const auto& [id, ch] : s.channels) {
    const auto schema = s.schemas.find(ch.schema_id);
    const auto it = s.stats.channel_message_counts.find(id);
    const std::uint64_t n = it == s.stats.channel_message_counts.end() ? 0 : it->second;
    std::string rate;
    if (duration > 0) rate = fmt::format("  {:.2f} Hz", static_cast<double>(n) / duration);
    std::printf("  %-32s %-36s %-6s %8llu msgs%s\n", ch.topic.c_str(),
                schema == s.schemas.end() ? "(no schema)" : schema->second.name.c_str(),
                ch.message_encoding.c_str(), static_cast<unsigned long long>(n), rate.c_str());
    for (const auto& [key, value] : ch.metadata) {
      std::printf("      %s: %s\n", key.c_str(), value.c_str());
    }
  }
}

// The summary is what the writer said it wrote, not what the file holds: a chunk damaged
// after the summary was written reads as intact there. So the file is also scanned from the
// start (chunk CRCs, data CRC, framing), unless --quick.
int verify(const std::string& file) {
  const mcap::RecoverResult r = mcap::recover(file);
  if (r.complete) {
    std::printf("verified:    every record, chunk CRC and the data CRC (%llu messages)\n",
                static_cast<unsigned long long>(r.statistics.message_count));
    return 0;
  }
  std::printf("damage:      %s\n", r.error.c_str());
  std::printf("recovered:   %llu complete messages before the damage (--recover lists them)\n",
              static_cast<unsigned long long>(r.statistics.message_count));
  return kDamaged;
}

int info(const std::string& file, bool quick) {
  mcap::Reader reader(file);
  Summary s;
  s.header = reader.header();
  s.schemas = reader.schemas();
  s.channels = reader.channels();
  s.stats = reader.statistics();
  for (const mcap::ChunkIndex& ci : reader.chunk_indexes()) {
    ++s.compressions[ci.compression];
    s.compressed += ci.compressed_size;
    s.uncompressed += ci.uncompressed_size;
  }
  print(file, reader.file_size(),
        reader.indexed()          ? "summary (indexed)"
        : reader.notice().empty() ? "linear scan (no summary)"
                                  : "linear scan (footer or summary missing or damaged)",
        s);
  // What the scan of a file without a usable ending skipped is damage even with --quick.
  if (!reader.notice().empty()) std::printf("notice:      %s\n", reader.notice().c_str());
  for (const mcap::Damage& d : reader.damage())
    std::printf("skipped:     %s\n", reader.describe(d).c_str());
  if (quick) return reader.notice().empty() && reader.damage().empty() ? 0 : kDamaged;
  return verify(file);
}

int recover(const std::string& file) {
  const mcap::RecoverResult r = mcap::recover(file);
  Summary s;
  s.header = r.header;
  s.schemas = r.schemas;
  s.channels = r.channels;
  s.stats = r.statistics;
  s.compressions = r.chunk_compressions;
  print(file, std::filesystem::file_size(file), "linear scan (--recover)", s);
  if (r.complete) {
    std::printf("damage:      none, the file is intact\n");
    return 0;
  }
  std::printf("damage:      %s\n", r.error.c_str());
  std::printf("recovered:   %llu complete messages before the damage\n",
              static_cast<unsigned long long>(r.statistics.message_count));
  return kDamaged;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sensornet;
  CLI::App cli{"Show what an MCAP recording holds: topics, types, counts, time span, rate, size"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::string file;
  bool recover_mode = false;
  std::string log_level = "info";
  cli.add_option("FILE", file, "MCAP file")->required();
  cli.add_flag("--recover", recover_mode,
               "scan from the start: every complete message before the first damage, and where "
               "the damage is");
  bool quick = false;
  cli.add_flag("--quick", quick,
               "the summary only, without reading the file through to verify every chunk's CRC");
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    return rc == 0 ? 0 : kDamaged;
  }
  try {
    app::setup_logging("sensornet-info", log_level);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kDamaged;
  }
  try {
    return recover_mode ? recover(file) : info(file, quick);
  } catch (const mcap::Error& e) {
    spdlog::error("{}", e.what());
    return kDamaged;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}

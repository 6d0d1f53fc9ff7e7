#include "sensornet/recording/recording_reader.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <memory>

#include "sensornet/mcap/reader.hpp"
#include "sensornet/messages/cdr.hpp"
#include "sensornet/recording/recording_format.hpp"

namespace sensornet::recording {
namespace {

// Log time merged per pass of play(): a few seconds of a live system's maps and scans.
constexpr uint64_t kPlayWindowNs = 10'000'000'000ULL;

}  // namespace

AnyMessage decode_message(dds::TypeId type, std::span<const uint8_t> payload) {
  return dds::visit_type(type, [&]<class T>() { return AnyMessage(cdr::decode<T>(payload)); });
}

RecordingReader::RecordingReader(std::vector<std::filesystem::path> files)
    : files_(std::move(files)) {
  bool first = true;
  for (const auto& f : files_) {
    readers_.push_back(std::make_unique<mcap::Reader>(f));
    const mcap::Reader& reader = *readers_.back();
    const auto& st = reader.statistics();
    if (st.message_count > 0) {
      start_ns_ = first ? st.message_start_time : std::min(start_ns_, st.message_start_time);
      end_ns_ = first ? st.message_end_time : std::max(end_ns_, st.message_end_time);
      first = false;
    }
    for (const auto& [id, ch] : reader.channels()) {
      if (std::any_of(channels_.begin(), channels_.end(),
                      [&](const RecordedChannel& c) { return c.topic == ch.topic; }))
        continue;
      const auto schema = reader.schemas().find(ch.schema_id);
      if (schema == reader.schemas().end() || ch.message_encoding != kMessageEncoding) continue;
      const auto type = type_from_schema_name(schema->second.name);
      if (!type) continue;
      dds::QosSettings qos;
      try {
        qos = qos_from_metadata(ch.metadata);
      } catch (const std::invalid_argument& e) {
        throw mcap::Error(f, "channel '" + ch.topic + "': " + e.what());
      }
      channels_.push_back({f.string(), ch.topic, *type, qos});
    }
  }
}

PlaybackStats RecordingReader::play(const PlaybackOptions& options,
                                    const std::function<bool(const RecordedMessage&)>& callback) {
  // Each file's messages come in log-time order; several files are merged window by window
  // of log time, so memory holds one window's messages, not a whole hour of maps and scans.
  struct Pending {
    uint64_t log_time;
    std::size_t file;
    std::size_t index;
  };
  struct FileState {
    mcap::Reader* reader = nullptr;
    std::map<uint16_t, const RecordedChannel*> channels;  // channel id -> known channel
    std::vector<std::string> topics;
    std::vector<mcap::Message> messages;  // of the current window
    uint64_t read = 0;                    // handed out
  };
  PlaybackStats stats;
  std::vector<FileState> files(files_.size());
  // What each file's reader skipped, once the pass is over (or stopped).
  auto report = [&](PlaybackStats& s) -> PlaybackStats& {
    for (std::size_t i = 0; i < files.size(); ++i) {
      const mcap::Reader& r = *files[i].reader;
      if (r.notice().empty() && r.damage().empty()) continue;
      s.scanned_files += r.notice().empty() ? 0U : 1U;
      s.damaged_chunks += r.damage().size();
      s.damaged.push_back({files_[i].string(), r.notice(), r.damage(), files[i].read});
    }
    return s;
  };
  bool indexed = true;
  for (std::size_t i = 0; i < files_.size(); ++i) {
    FileState& f = files[i];
    f.reader = readers_[i].get();
    indexed = indexed && f.reader->indexed();
    for (const auto& [id, ch] : f.reader->channels()) {
      if (!topic_matches_any(options.topics, ch.topic)) continue;
      const auto known =
          std::find_if(channels_.begin(), channels_.end(),
                       [&](const RecordedChannel& c) { return c.topic == ch.topic; });
      const auto schema = f.reader->schemas().find(ch.schema_id);
      // A topic recorded under another type in a later file is not this channel.
      if (known == channels_.end() || schema == f.reader->schemas().end() ||
          type_from_schema_name(schema->second.name) != known->type) {
        ++stats.unknown_channels;
        continue;
      }
      f.channels[id] = &*known;
      f.topics.push_back(ch.topic);
    }
  }
  const uint64_t first_ns = std::max(options.start_ns, start_ns_);
  const uint64_t last_ns = std::min(options.end_ns, end_ns_);
  // A file without a summary is scanned whole for every query: read it in one window.
  const uint64_t window = indexed ? kPlayWindowNs : std::numeric_limits<uint64_t>::max();
  bool first = true;
  for (uint64_t w0 = first_ns; w0 <= last_ns;) {
    const uint64_t w1 = last_ns - w0 < window ? last_ns : w0 + window - 1;
    std::vector<Pending> order;
    for (std::size_t i = 0; i < files.size(); ++i) {
      FileState& f = files[i];
      f.messages.clear();
      if (f.channels.empty()) continue;
      mcap::ReadOptions read;
      read.topics = f.topics;
      read.start = w0;
      read.end = w1;
      f.messages = f.reader->read_messages(read);
      for (std::size_t k = 0; k < f.messages.size(); ++k)
        order.push_back({f.messages[k].log_time, i, k});
    }
    std::stable_sort(order.begin(), order.end(),
                     [](const Pending& a, const Pending& b) { return a.log_time < b.log_time; });
    for (const Pending& p : order) {
      const mcap::Message& m = files[p.file].messages[p.index];
      const auto ch = files[p.file].channels.find(m.channel_id);
      if (ch == files[p.file].channels.end()) continue;
      RecordedMessage out{ch->second, m.log_time, m.publish_time, &m.data, {}};
      try {
        out.message = decode_message(ch->second->type, m.data);
      } catch (const std::exception& e) {
        if (stats.undecodable++ == 0)
          stats.first_error = files_[p.file].string() + ": " + ch->second->topic + " at log time " +
                              std::to_string(m.log_time) + " ns: " + e.what();
        continue;
      }
      if (first) stats.first_log_time_ns = m.log_time;
      first = false;
      stats.last_log_time_ns = m.log_time;
      ++stats.messages;
      ++files[p.file].read;
      if (!callback(out)) return report(stats);
    }
    if (w1 == last_ns) break;
    w0 = w1 + 1;
  }
  return report(stats);
}

std::vector<std::string> damage_warnings(const PlaybackStats& stats) {
  std::vector<std::string> lines;
  for (const DamagedFile& f : stats.damaged) {
    std::string line = f.notice.empty() ? f.file + ": " : f.notice + "; ";
    if (!f.chunks.empty()) {
      line += std::to_string(f.chunks.size()) + " damaged chunk" +
              (f.chunks.size() == 1 ? "" : "s") + " skipped (";
      constexpr std::size_t kListed = 3;
      for (std::size_t i = 0; i < f.chunks.size() && i < kListed; ++i) {
        line += (i == 0 ? "offset " : "; offset ") + std::to_string(f.chunks[i].offset) + ": " +
                f.chunks[i].what;
      }
      if (f.chunks.size() > kListed)
        line += "; " + std::to_string(f.chunks.size() - kListed) + " more";
      line += "); ";
    }
    lines.push_back(line + std::to_string(f.messages) + " messages read");
  }
  return lines;
}

}  // namespace sensornet::recording

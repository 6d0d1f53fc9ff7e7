#include "sensornet/record/recording_reader.hpp"

#include <algorithm>
#include <map>
#include <memory>

#include "sensornet/mcap/reader.hpp"
#include "sensornet/messages/cdr.hpp"
#include "sensornet/record/recording_format.hpp"

namespace sensornet::record {

AnyMessage decode_message(dds::TypeId type, std::span<const uint8_t> payload) {
  return dds::visit_type(type, [&]<class T>() { return AnyMessage(cdr::decode<T>(payload)); });
}

RecordingReader::RecordingReader(std::vector<std::filesystem::path> files)
    : files_(std::move(files)) {
  bool first = true;
  for (const auto& f : files_) {
    mcap::Reader reader(f);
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
  // Each file's messages come in log-time order; several files are merged by holding their
  // messages in memory (a recording plus a node's outputs, or a split recording).
  struct Pending {
    uint64_t log_time;
    std::size_t file;
    std::size_t index;
  };
  struct FileMessages {
    std::vector<mcap::Message> messages;
    std::map<uint16_t, const RecordedChannel*> channels;  // channel id -> known channel
  };
  PlaybackStats stats;
  std::vector<FileMessages> per_file(files_.size());
  mcap::ReadOptions read;
  read.start = options.start_ns;
  read.end = options.end_ns;
  for (std::size_t i = 0; i < files_.size(); ++i) {
    mcap::Reader reader(files_[i]);
    for (const auto& [id, ch] : reader.channels()) {
      if (!topic_matches_any(options.topics, ch.topic)) continue;
      const auto known =
          std::find_if(channels_.begin(), channels_.end(),
                       [&](const RecordedChannel& c) { return c.topic == ch.topic; });
      const auto schema = reader.schemas().find(ch.schema_id);
      // A topic recorded under another type in a later file is not this channel.
      if (known == channels_.end() || schema == reader.schemas().end() ||
          type_from_schema_name(schema->second.name) != known->type) {
        ++stats.unknown_channels;
        continue;
      }
      per_file[i].channels[id] = &*known;
      read.topics.push_back(ch.topic);
    }
    if (per_file[i].channels.empty()) continue;
    per_file[i].messages = reader.read_messages(read);
    read.topics.clear();
  }
  std::vector<Pending> order;
  for (std::size_t f = 0; f < per_file.size(); ++f)
    for (std::size_t k = 0; k < per_file[f].messages.size(); ++k)
      order.push_back({per_file[f].messages[k].log_time, f, k});
  std::stable_sort(order.begin(), order.end(),
                   [](const Pending& a, const Pending& b) { return a.log_time < b.log_time; });
  bool first = true;
  for (const Pending& p : order) {
    const mcap::Message& m = per_file[p.file].messages[p.index];
    const auto ch = per_file[p.file].channels.find(m.channel_id);
    if (ch == per_file[p.file].channels.end()) continue;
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
    if (!callback(out)) break;
  }
  return stats;
}

}  // namespace sensornet::record

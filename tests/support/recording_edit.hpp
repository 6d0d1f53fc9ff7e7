#pragma once
// Copies of a recording with something slipped in, for the offline runs' bad-input tests:
// every message of `from` is written to `to` as it was (same topics, types, times, payloads),
// and `extra(writer, message, topic)` may add messages after each one.

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include "sensornet/mcap/reader.hpp"
#include "sensornet/recording/recording_format.hpp"
#include "sensornet/recording/recording_writer.hpp"

namespace sensornet::testing {

using ExtraMessages =
    std::function<void(recording::RecordingWriter&, const mcap::Message&, const std::string&)>;

inline void copy_recording(const std::filesystem::path& from, const std::filesystem::path& to,
                           const ExtraMessages& extra) {
  mcap::Reader reader(from);
  recording::RecordingWriter writer(to);
  reader.for_each_message({}, [&](const mcap::Message& m) {
    const mcap::Channel& ch = reader.channels().at(m.channel_id);
    const auto type = recording::type_from_schema_name(reader.schemas().at(ch.schema_id).name);
    const recording::TopicEntry* topic = recording::find_system_topic(ch.topic);
    if (!type || topic == nullptr) throw std::runtime_error("not a sensornet channel: " + ch.topic);
    writer.write_payload(ch.topic, *type, topic->profile, m.data, m.log_time, m.publish_time);
    if (extra) extra(writer, m, ch.topic);
    return true;
  });
  writer.close();
}

}  // namespace sensornet::testing

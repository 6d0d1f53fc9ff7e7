#pragma once
// Writes sensornet messages into MCAP in the layout of recording_format.hpp: a schema per
// type and a channel per topic, added on first use. Used by the recorder (payloads as
// received) and by offline runs and the scenario runner (messages encoded here). No DDS.
// Not thread-safe: one thread writes.

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sensornet/dds/qos.hpp"
#include "sensornet/dds/type_id.hpp"
#include "sensornet/mcap/writer.hpp"
#include "sensornet/messages/cdr.hpp"

namespace sensornet::recording {

class RecordingWriter {
 public:
  // `file`: the MCAP file, or with split limits the base of file_0.mcap, file_1.mcap, ...
  RecordingWriter(std::filesystem::path file, mcap::WriterOptions options = {},
                  mcap::SplitOptions split = {});

  // A payload as a DDS reader delivered it (CDR with its encapsulation header).
  void write_payload(std::string_view topic, dds::TypeId type, dds::QosProfile profile,
                     std::span<const uint8_t> payload, uint64_t log_time_ns,
                     uint64_t publish_time_ns);
  // A message of a type sensornet does not define, on a channel of its own (e.g. the ROS 2
  // visualisation channels of docs/foxglove.md): its schema (by name and encoding, added on
  // first use) and the channel's message encoding as given. A topic keeps its schema.
  struct ForeignSchema {
    std::string_view name;
    std::string_view encoding;  // e.g. "ros2msg"
    std::string_view text;
  };
  void write_foreign(std::string_view topic, const ForeignSchema& schema,
                     std::string_view message_encoding, std::span<const uint8_t> payload,
                     uint64_t log_time_ns, uint64_t publish_time_ns);
  // A message of a system topic (topics.hpp), encoded here; publish time = its header stamp.
  template <class T>
  void write(std::string_view topic, const T& message, uint64_t log_time_ns) {
    const auto bytes = cdr::encode(message);
    write_payload(topic, dds::TypeTraits<T>::kId, profile_of(topic), bytes, log_time_ns,
                  static_cast<uint64_t>(std::max<int64_t>(0, message.header.stamp.nanoseconds())));
  }

  void flush() { writer_.flush(); }
  void close() { writer_.close(); }
  const std::vector<std::filesystem::path>& files() const { return writer_.files(); }
  uint64_t messages() const { return messages_; }
  const std::map<std::string, uint64_t>& counts() const { return counts_; }

 private:
  static dds::QosProfile profile_of(std::string_view topic);  // throws for a non-system topic

  mcap::SplitWriter writer_;
  std::map<dds::TypeId, uint16_t> schemas_;
  struct ChannelRef {
    uint16_t id;
    dds::TypeId type;
    uint32_t sequence = 0;
  };
  std::map<std::string, ChannelRef, std::less<>> channels_;
  std::map<std::string, uint16_t, std::less<>> foreign_schemas_;  // by name
  struct ForeignChannel {
    uint16_t id;
    std::string schema;
    uint32_t sequence = 0;
  };
  std::map<std::string, ForeignChannel, std::less<>> foreign_channels_;
  std::map<std::string, uint64_t> counts_;
  uint64_t messages_ = 0;
};

}  // namespace sensornet::recording

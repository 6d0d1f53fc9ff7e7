#include "sensornet/recording/recording_writer.hpp"

#include <stdexcept>

#include "sensornet/recording/recording_format.hpp"

namespace sensornet::recording {

RecordingWriter::RecordingWriter(std::filesystem::path file, mcap::WriterOptions options,
                                 mcap::SplitOptions split)
    : writer_(std::move(file), std::move(options), split) {}

dds::QosProfile RecordingWriter::profile_of(std::string_view topic) {
  const TopicEntry* t = find_system_topic(topic);
  if (t == nullptr)
    throw std::invalid_argument("'" + std::string(topic) + "' is not a sensornet topic");
  return t->profile;
}

void RecordingWriter::write_payload(std::string_view topic, dds::TypeId type,
                                    dds::QosProfile profile, std::span<const uint8_t> payload,
                                    uint64_t log_time_ns, uint64_t publish_time_ns) {
  auto ch = channels_.find(topic);
  if (ch == channels_.end()) {
    auto schema = schemas_.find(type);
    if (schema == schemas_.end()) {
      schema =
          schemas_
              .emplace(type, writer_.add_schema(schema_name(type), std::string(kSchemaEncoding),
                                                schema_text(type)))
              .first;
    }
    const uint16_t id = writer_.add_channel(schema->second, std::string(topic),
                                            std::string(kMessageEncoding), qos_metadata(profile));
    ch = channels_.emplace(std::string(topic), ChannelRef{id, type}).first;
  } else if (ch->second.type != type) {
    throw std::invalid_argument("topic '" + std::string(topic) + "' was recorded as " +
                                schema_name(ch->second.type) + ", not " + schema_name(type));
  }
  writer_.write(ch->second.id, ch->second.sequence++, log_time_ns, publish_time_ns, payload);
  ++counts_[ch->first];
  ++messages_;
}

void RecordingWriter::write_foreign(std::string_view topic, const ForeignSchema& schema,
                                    std::string_view message_encoding,
                                    std::span<const uint8_t> payload, uint64_t log_time_ns,
                                    uint64_t publish_time_ns) {
  if (find_system_topic(topic) != nullptr)
    throw std::invalid_argument("'" + std::string(topic) + "' is a sensornet topic");
  auto ch = foreign_channels_.find(topic);
  if (ch == foreign_channels_.end()) {
    auto sc = foreign_schemas_.find(schema.name);
    if (sc == foreign_schemas_.end()) {
      sc = foreign_schemas_
               .emplace(std::string(schema.name),
                        writer_.add_schema(std::string(schema.name), std::string(schema.encoding),
                                           std::string(schema.text)))
               .first;
    }
    const uint16_t id =
        writer_.add_channel(sc->second, std::string(topic), std::string(message_encoding));
    ch = foreign_channels_.emplace(std::string(topic), ForeignChannel{id, std::string(schema.name)})
             .first;
  } else if (ch->second.schema != schema.name) {
    throw std::invalid_argument("topic '" + std::string(topic) + "' was recorded as " +
                                ch->second.schema + ", not " + std::string(schema.name));
  }
  writer_.write(ch->second.id, ch->second.sequence++, log_time_ns, publish_time_ns, payload);
  ++counts_[ch->first];
  ++messages_;
}

}  // namespace sensornet::recording

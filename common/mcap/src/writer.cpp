#include "sensornet/mcap/writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "format.hpp"
#include "sensornet/version.hpp"

namespace sensornet::mcap {

using detail::Buffer;

Writer::Writer(std::filesystem::path file, WriterOptions options)
    : file_(std::move(file)), options_(std::move(options)) {
  if (options_.library.empty()) options_.library = std::string("sensornet ") + kVersion;
  if (options_.chunk_size == 0) options_.chunk_size = 1;
  out_.open(file_, std::ios::binary | std::ios::trunc);
  if (!out_) throw Error(file_, std::string("cannot create: ") + std::strerror(errno));
  Buffer b;
  b.raw(detail::kMagic);
  const std::size_t at = detail::begin_record(b, detail::kHeader);
  b.string(options_.profile);
  b.string(options_.library);
  detail::end_record(b, at);
  emit(b.bytes());
  out_.flush();
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
  }
}

void Writer::emit(std::span<const std::uint8_t> bytes) {
  out_.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw Error(file_, pos_, std::string("write failed: ") + std::strerror(errno));
  pos_ += bytes.size();
  if (in_summary_) {
    summary_crc_ = detail::crc32_update(summary_crc_, bytes);
  } else if (options_.data_crc) {
    data_crc_ = detail::crc32_update(data_crc_, bytes);
  }
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 std::span<const std::uint8_t> data) {
  if (closed_) throw std::logic_error("mcap::Writer: add_schema after close");
  if (schemas_.size() >= 0xFFFEu) throw std::length_error("mcap::Writer: too many schemas");
  Schema s;
  s.id = static_cast<std::uint16_t>(schemas_.size() + 1);
  s.name = name;
  s.encoding = encoding;
  s.data.assign(data.begin(), data.end());
  Buffer b;
  const std::size_t at = detail::begin_record(b, detail::kSchema);
  b.u16(s.id);
  b.string(s.name);
  b.string(s.encoding);
  b.bytes32(s.data);
  detail::end_record(b, at);
  chunk_.insert(chunk_.end(), b.bytes().begin(), b.bytes().end());
  schemas_.push_back(std::move(s));
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return schemas_.back().id;
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 const std::string& text) {
  return add_schema(name, encoding,
                    std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (closed_) throw std::logic_error("mcap::Writer: add_channel after close");
  if (schema_id > schemas_.size()) {
    throw std::invalid_argument("mcap::Writer: unknown schema id " + std::to_string(schema_id));
  }
  if (channels_.size() >= 0xFFFEu) throw std::length_error("mcap::Writer: too many channels");
  Channel ch;
  ch.id = static_cast<std::uint16_t>(channels_.size() + 1);
  ch.schema_id = schema_id;
  ch.topic = topic;
  ch.message_encoding = message_encoding;
  ch.metadata = metadata;
  Buffer b;
  const std::size_t at = detail::begin_record(b, detail::kChannel);
  b.u16(ch.id);
  b.u16(ch.schema_id);
  b.string(ch.topic);
  b.string(ch.message_encoding);
  b.string_map(ch.metadata);
  detail::end_record(b, at);
  chunk_.insert(chunk_.end(), b.bytes().begin(), b.bytes().end());
  channels_.push_back(std::move(ch));
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  return channels_.back().id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, Timestamp log_time,
                   Timestamp publish_time, std::span<const std::uint8_t> data) {
  if (closed_) throw std::logic_error("mcap::Writer: write after close");
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw std::invalid_argument("mcap::Writer: unknown channel id " + std::to_string(channel_id));
  }
  const std::uint64_t offset = chunk_.size();
  Buffer b;
  b.u8(detail::kMessage);
  b.u64(detail::kMessageHeader + data.size());
  b.u16(channel_id);
  b.u32(sequence);
  b.u64(log_time);
  b.u64(publish_time);
  chunk_.insert(chunk_.end(), b.bytes().begin(), b.bytes().end());
  chunk_.insert(chunk_.end(), data.begin(), data.end());
  chunk_index_[channel_id].emplace_back(log_time, offset);
  if (!chunk_has_messages_) {
    chunk_start_ = chunk_end_ = log_time;
    chunk_has_messages_ = true;
  } else {
    chunk_start_ = std::min(chunk_start_, log_time);
    chunk_end_ = std::max(chunk_end_, log_time);
  }
  if (stats_.message_count == 0) {
    stats_.message_start_time = stats_.message_end_time = log_time;
  } else {
    stats_.message_start_time = std::min(stats_.message_start_time, log_time);
    stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  }
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::write(const Message& message) {
  write(message.channel_id, message.sequence, message.log_time, message.publish_time, message.data);
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  const std::vector<std::uint8_t> compressed =
      detail::compress(options_.compression, options_.compression_level, chunk_);
  ChunkIndex ci;
  ci.message_start_time = chunk_has_messages_ ? chunk_start_ : 0;
  ci.message_end_time = chunk_has_messages_ ? chunk_end_ : 0;
  ci.chunk_start_offset = pos_;
  ci.compression = compression_name(options_.compression);
  ci.compressed_size = compressed.size();
  ci.uncompressed_size = chunk_.size();

  Buffer b;
  const std::size_t at = detail::begin_record(b, detail::kChunk);
  b.u64(ci.message_start_time);
  b.u64(ci.message_end_time);
  b.u64(ci.uncompressed_size);
  b.u32(options_.chunk_crc ? detail::crc32(chunk_) : 0u);
  b.string(ci.compression);
  b.u64(compressed.size());
  b.patch_u64(at + 1, b.size() - detail::kRecordHeader + compressed.size());
  emit(b.bytes());
  emit(compressed);
  ci.chunk_length = pos_ - ci.chunk_start_offset;

  const std::uint64_t index_start = pos_;
  for (const auto& [channel_id, entries] : chunk_index_) {
    Buffer mi;
    const std::size_t mat = detail::begin_record(mi, detail::kMessageIndex);
    mi.u16(channel_id);
    mi.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      mi.u64(time);
      mi.u64(offset);
    }
    detail::end_record(mi, mat);
    ci.message_index_offsets[channel_id] = pos_;
    emit(mi.bytes());
  }
  ci.message_index_length = pos_ - index_start;
  out_.flush();
  if (!out_) throw Error(file_, pos_, std::string("write failed: ") + std::strerror(errno));

  chunk_indexes_.push_back(std::move(ci));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::flush() {
  if (closed_) return;
  flush_chunk();
  out_.flush();
  if (!out_) throw Error(file_, pos_, std::string("flush failed: ") + std::strerror(errno));
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();

  Buffer end;
  const std::size_t eat = detail::begin_record(end, detail::kDataEnd);
  end.u32(options_.data_crc ? (data_crc_ ^ 0xFFFFFFFFu) : 0u);
  detail::end_record(end, eat);
  emit(end.bytes());

  const std::uint64_t summary_start = pos_;
  in_summary_ = true;
  struct Group {
    std::uint8_t op;
    std::uint64_t start;
    std::uint64_t length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, const Buffer& b) {
    if (b.size() == 0) return;
    groups.push_back({op, pos_, b.size()});
    emit(b.bytes());
  };

  Buffer schemas;
  for (const Schema& s : schemas_) {
    const std::size_t at = detail::begin_record(schemas, detail::kSchema);
    schemas.u16(s.id);
    schemas.string(s.name);
    schemas.string(s.encoding);
    schemas.bytes32(s.data);
    detail::end_record(schemas, at);
  }
  group(detail::kSchema, schemas);

  Buffer channels;
  for (const Channel& ch : channels_) {
    const std::size_t at = detail::begin_record(channels, detail::kChannel);
    channels.u16(ch.id);
    channels.u16(ch.schema_id);
    channels.string(ch.topic);
    channels.string(ch.message_encoding);
    channels.string_map(ch.metadata);
    detail::end_record(channels, at);
  }
  group(detail::kChannel, channels);

  Buffer stats;
  {
    const std::size_t at = detail::begin_record(stats, detail::kStatistics);
    stats.u64(stats_.message_count);
    stats.u16(stats_.schema_count);
    stats.u32(stats_.channel_count);
    stats.u32(stats_.attachment_count);
    stats.u32(stats_.metadata_count);
    stats.u32(stats_.chunk_count);
    stats.u64(stats_.message_start_time);
    stats.u64(stats_.message_end_time);
    stats.u16_u64_map(stats_.channel_message_counts);
    detail::end_record(stats, at);
  }
  group(detail::kStatistics, stats);

  Buffer chunks;
  for (const ChunkIndex& ci : chunk_indexes_) {
    const std::size_t at = detail::begin_record(chunks, detail::kChunkIndex);
    chunks.u64(ci.message_start_time);
    chunks.u64(ci.message_end_time);
    chunks.u64(ci.chunk_start_offset);
    chunks.u64(ci.chunk_length);
    chunks.u16_u64_map(ci.message_index_offsets);
    chunks.u64(ci.message_index_length);
    chunks.string(ci.compression);
    chunks.u64(ci.compressed_size);
    chunks.u64(ci.uncompressed_size);
    detail::end_record(chunks, at);
  }
  group(detail::kChunkIndex, chunks);

  const std::uint64_t summary_offset_start = pos_;
  Buffer offsets;
  for (const Group& g : groups) {
    const std::size_t at = detail::begin_record(offsets, detail::kSummaryOffset);
    offsets.u8(g.op);
    offsets.u64(g.start);
    offsets.u64(g.length);
    detail::end_record(offsets, at);
  }
  if (offsets.size() > 0) emit(offsets.bytes());

  Buffer footer;
  footer.u8(detail::kFooter);
  footer.u64(detail::kFooterContent);
  footer.u64(summary_start);
  footer.u64(summary_offset_start);
  emit(footer.bytes());
  Buffer tail;
  tail.u32(options_.summary_crc ? (summary_crc_ ^ 0xFFFFFFFFu) : 0u);
  tail.raw(detail::kMagic);
  emit(tail.bytes());
  out_.close();
  if (!out_) throw Error(file_, std::string("closing failed: ") + std::strerror(errno));
}

std::uint64_t Writer::bytes_written() const { return pos_ + chunk_.size(); }

// ---------------------------------------------------------------------------------------------

SplitWriter::SplitWriter(std::filesystem::path base, WriterOptions options, SplitOptions split)
    : options_(std::move(options)), split_(split) {
  if (base.extension() == ".mcap") base.replace_extension();
  stem_ = std::move(base);
  open_next();
}

void SplitWriter::open_next() {
  if (writer_) writer_->close();
  // With no limit there is one file, named as asked.
  const bool splits = split_.max_bytes > 0 || split_.max_duration_ns > 0;
  std::filesystem::path next = stem_;
  next += splits ? "_" + std::to_string(files_.size()) + ".mcap" : std::string(".mcap");
  writer_ = std::make_unique<Writer>(next, options_);
  files_.push_back(next);
  for (const Schema& s : schemas_) writer_->add_schema(s.name, s.encoding, s.data);
  for (const Channel& ch : channels_) {
    writer_->add_channel(ch.schema_id, ch.topic, ch.message_encoding, ch.metadata);
  }
  file_has_messages_ = false;
}

std::uint16_t SplitWriter::add_schema(const std::string& name, const std::string& encoding,
                                      const std::string& text) {
  const std::uint16_t id = writer_->add_schema(name, encoding, text);
  Schema s;
  s.id = id;
  s.name = name;
  s.encoding = encoding;
  s.data.assign(text.begin(), text.end());
  schemas_.push_back(std::move(s));
  return id;
}

std::uint16_t SplitWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                       const std::string& message_encoding,
                                       const std::map<std::string, std::string>& metadata) {
  const std::uint16_t id = writer_->add_channel(schema_id, topic, message_encoding, metadata);
  channels_.push_back(Channel{id, schema_id, topic, message_encoding, metadata});
  return id;
}

void SplitWriter::write(std::uint16_t channel_id, std::uint32_t sequence, Timestamp log_time,
                        Timestamp publish_time, std::span<const std::uint8_t> data) {
  if (file_has_messages_) {
    const bool too_big = split_.max_bytes > 0 && writer_->bytes_written() >= split_.max_bytes;
    const bool too_long = split_.max_duration_ns > 0 && log_time >= file_start_ &&
                          log_time - file_start_ >= split_.max_duration_ns;
    if (too_big || too_long) open_next();
  }
  if (!file_has_messages_) {
    file_has_messages_ = true;
    file_start_ = log_time;
  }
  writer_->write(channel_id, sequence, log_time, publish_time, data);
}

void SplitWriter::close() {
  if (writer_) writer_->close();
}

}  // namespace sensornet::mcap

#pragma once
// MCAP writer: Header, then chunks (Schema, Channel and Message records, each chunk followed
// by its Message Index records), DataEnd with the data-section CRC, the Summary section
// (Schemas, Channels, Statistics, Chunk Indexes), Summary Offsets, Footer with the summary CRC.
// Each finished chunk is flushed to the file, so a writer killed mid-run leaves every chunk
// before the current one readable with recover().

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sensornet/mcap/types.hpp"

namespace sensornet::mcap {

struct WriterOptions {
  std::string profile = "";  // no well-known profile: our payloads are OMG IDL + CDR
  std::string library;       // empty: "sensornet <version>"
  Compression compression = Compression::kZstd;
  int compression_level = 0;               // 0: the library's default
  std::uint64_t chunk_size = 1024 * 1024;  // target uncompressed bytes per chunk
  bool chunk_crc = true;                   // CRC32 of each chunk's uncompressed records
  bool data_crc = true;                    // CRC32 of the data section, in DataEnd
  bool summary_crc = true;                 // CRC32 of summary + summary offsets, in the Footer
};

class Writer {
 public:
  // Creates (truncates) `file` and writes the magic and Header. Throws Error.
  explicit Writer(std::filesystem::path file, WriterOptions options = {});
  ~Writer();  // closes; errors are swallowed (call close() to see them)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids are assigned 1, 2, ... in call order.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           std::span<const std::uint8_t> data);
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& text);
  // schema_id 0: no schema. Throws std::invalid_argument for an unknown schema id.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});

  // Throws std::invalid_argument for an unknown channel, Error when the file cannot be written.
  void write(std::uint16_t channel_id, std::uint32_t sequence, Timestamp log_time,
             Timestamp publish_time, std::span<const std::uint8_t> data);
  void write(const Message& message);

  // Ends the open chunk (if it has records) and flushes the file: everything written so far is
  // on disk and recoverable even if the process dies. For low-rate recordings, call it
  // periodically; each call may end a small chunk.
  void flush();

  // Flushes the open chunk and writes DataEnd, the summary, the footer and the magic.
  void close();
  bool closed() const { return closed_; }

  // Bytes in the file so far plus the open chunk's uncompressed size.
  std::uint64_t bytes_written() const;
  const Statistics& statistics() const { return stats_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  void emit(std::span<const std::uint8_t> bytes);
  void flush_chunk();

  std::filesystem::path file_;
  WriterOptions options_;
  std::ofstream out_;
  std::uint64_t pos_ = 0;
  std::uint32_t data_crc_ = 0xFFFFFFFFu;
  std::uint32_t summary_crc_ = 0xFFFFFFFFu;
  bool in_summary_ = false;
  bool closed_ = false;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;

  // The open chunk.
  std::vector<std::uint8_t> chunk_;
  Timestamp chunk_start_ = 0;
  Timestamp chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<Timestamp, std::uint64_t>>> chunk_index_;
};

// Rotation: a new file when the current one reaches max_bytes (approximately: checked before
// each message) or spans max_duration of log time. 0 disables either limit.
struct SplitOptions {
  std::uint64_t max_bytes = 0;
  std::uint64_t max_duration_ns = 0;
};

// Writes base_0.mcap, base_1.mcap, ... ("base.mcap" or "base" give the same names); with
// neither limit set, the one file base.mcap. Every file
// carries all schemas and channels (same ids), so each one is readable on its own.
class SplitWriter {
 public:
  // Not thread-safe (nor is Writer): one thread writes.
  SplitWriter(std::filesystem::path base, WriterOptions options, SplitOptions split);
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& text);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  void write(std::uint16_t channel_id, std::uint32_t sequence, Timestamp log_time,
             Timestamp publish_time, std::span<const std::uint8_t> data);
  void flush() { writer_->flush(); }
  void close();
  // Files created so far, in order (the last one is open until close()).
  const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  void open_next();

  std::filesystem::path stem_;
  WriterOptions options_;
  SplitOptions split_;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<std::filesystem::path> files_;
  std::unique_ptr<Writer> writer_;
  bool file_has_messages_ = false;
  Timestamp file_start_ = 0;
};

}  // namespace sensornet::mcap

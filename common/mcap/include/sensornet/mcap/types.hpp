#pragma once
// MCAP records as sensornet sees them (https://mcap.dev/spec, major version 0).
// Times are nanoseconds; byte offsets are from the start of the file.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sensornet::mcap {

using Timestamp = std::uint64_t;
using Bytes = std::vector<std::uint8_t>;

enum class Compression { kNone, kZstd, kLz4 };
// The chunk's compression string as the spec names it: "", "zstd", "lz4".
const char* compression_name(Compression compression);
// Parses "none"/"", "zstd", "lz4"; throws std::invalid_argument otherwise.
Compression parse_compression(const std::string& name);

struct Header {
  std::string profile;
  std::string library;
};

struct Schema {
  std::uint16_t id = 0;  // 0 is reserved for "no schema"
  std::string name;
  std::string encoding;  // "omgidl" for sensornet
  Bytes data;            // the IDL text
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr" for sensornet
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  Timestamp log_time = 0;
  Timestamp publish_time = 0;
  Bytes data;  // opaque (for sensornet: CDR with its encapsulation header)
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  Timestamp message_start_time = 0;
  Timestamp message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct ChunkIndex {
  Timestamp message_start_time = 0;
  Timestamp message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;  // the whole Chunk record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

// Every failure reading or writing a file: the message names the file and, when it is about
// the file's contents, the byte offset where the problem is.
class Error : public std::runtime_error {
 public:
  Error(const std::filesystem::path& file, const std::string& what);
  Error(const std::filesystem::path& file, std::uint64_t offset, const std::string& what);
  const std::filesystem::path& file() const { return file_; }
  const std::optional<std::uint64_t>& offset() const { return offset_; }

 private:
  std::filesystem::path file_;
  std::optional<std::uint64_t> offset_;
};

}  // namespace sensornet::mcap

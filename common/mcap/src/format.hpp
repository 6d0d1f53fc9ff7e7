#pragma once
// Internal: the MCAP wire primitives (little-endian integers, prefixed strings, maps),
// CRC32 and chunk compression.

#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensornet/mcap/types.hpp"

namespace sensornet::mcap::detail {

inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
const char* op_name(std::uint8_t op);

inline constexpr std::uint64_t kRecordHeader = 9;    // opcode + uint64 length
inline constexpr std::uint64_t kFooterContent = 20;  // summary_start, offset_start, crc
inline constexpr std::uint64_t kMessageHeader = 22;  // channel, sequence, log, publish
// Chunks larger than this (uncompressed) are treated as damage rather than allocated.
inline constexpr std::uint64_t kMaxChunkUncompressed = 1ull << 31;

// CRC32 (IEEE 802.3, reflected 0xEDB88320), as zlib and the MCAP spec use.
// Incremental: state starts at 0xFFFFFFFF; the CRC is state ^ 0xFFFFFFFF.
std::uint32_t crc32_update(std::uint32_t state, std::span<const std::uint8_t> data);
inline std::uint32_t crc32(std::span<const std::uint8_t> data) {
  return crc32_update(0xFFFFFFFFu, data) ^ 0xFFFFFFFFu;
}

class Buffer {
 public:
  std::vector<std::uint8_t>& bytes() { return bytes_; }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::size_t size() const { return bytes_.size(); }
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void raw(std::span<const std::uint8_t> data) {
    bytes_.insert(bytes_.end(), data.begin(), data.end());
  }
  void string(const std::string& s);
  void bytes32(std::span<const std::uint8_t> data);
  void string_map(const std::map<std::string, std::string>& map);
  void u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& map);
  // Patches a uint64 at `at` (for record lengths written before the content).
  void patch_u64(std::size_t at, std::uint64_t v);

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t> bytes_;
};

// Starts a record: opcode and a length placeholder; end_record() fills the length in.
std::size_t begin_record(Buffer& buffer, Op op);
void end_record(Buffer& buffer, std::size_t start);

// Thrown by Cursor when a record's content is shorter than its fields say.
class Malformed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Cursor {
 public:
  explicit Cursor(std::span<const std::uint8_t> data) : data_(data) {}
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  bool done() const { return pos_ == data_.size(); }
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::span<const std::uint8_t> take(std::uint64_t n, const char* what);
  std::string string(const char* what);
  std::span<const std::uint8_t> bytes32(const char* what);
  std::span<const std::uint8_t> bytes64(const char* what);
  std::map<std::string, std::string> string_map(const char* what);
  std::map<std::uint16_t, std::uint64_t> u16_u64_map(const char* what);

 private:
  std::uint64_t le(int n);
  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
};

// Chunk compression. decompress() throws Malformed unless it yields exactly `size` bytes.
std::vector<std::uint8_t> compress(Compression compression, int level,
                                   std::span<const std::uint8_t> data);
std::vector<std::uint8_t> decompress(const std::string& compression,
                                     std::span<const std::uint8_t> data, std::uint64_t size);
// Best effort for a truncated chunk: whatever decompresses from the bytes present (at most
// `size` bytes); never throws for bad data.
std::vector<std::uint8_t> decompress_prefix(const std::string& compression,
                                            std::span<const std::uint8_t> data, std::uint64_t size);

// Record parsers (content only, no opcode/length). Throw Malformed.
Header parse_header(std::span<const std::uint8_t> content);
Schema parse_schema(std::span<const std::uint8_t> content);
Channel parse_channel(std::span<const std::uint8_t> content);
Message parse_message(std::span<const std::uint8_t> content);
Statistics parse_statistics(std::span<const std::uint8_t> content);
ChunkIndex parse_chunk_index(std::span<const std::uint8_t> content);

struct ChunkRecord {
  Timestamp message_start_time = 0;
  Timestamp message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  std::uint64_t records_size = 0;         // as declared
  std::span<const std::uint8_t> records;  // may be shorter than declared (truncated file)
};
// With allow_short, records may be cut short (for recovery); otherwise that is Malformed.
ChunkRecord parse_chunk(std::span<const std::uint8_t> content, bool allow_short = false);

// A chunk's records, decompressed and CRC-checked. Throws Malformed (CRC mismatch, bad
// compression, a malformed inner record). Schemas and channels inside the chunk are returned
// too, in order.
struct DecodedChunk {
  ChunkRecord record;
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Message> messages;
};
DecodedChunk decode_chunk(std::span<const std::uint8_t> content);
// The complete records at the start of `records` (a truncated chunk's decodable prefix).
void decode_records(std::span<const std::uint8_t> records, DecodedChunk& out, bool allow_short);

}  // namespace sensornet::mcap::detail

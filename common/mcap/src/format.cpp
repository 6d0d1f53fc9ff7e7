#include "format.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>

namespace sensornet::mcap {

const char* compression_name(Compression compression) {
  switch (compression) {
    case Compression::kNone: return "";
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
  }
  return "";
}

Compression parse_compression(const std::string& name) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  throw std::invalid_argument("unknown MCAP chunk compression '" + name + "' (zstd, lz4 or none)");
}

Error::Error(const std::filesystem::path& file, const std::string& what)
    : std::runtime_error(file.string() + ": " + what), file_(file) {}

Error::Error(const std::filesystem::path& file, std::uint64_t offset, const std::string& what)
    : std::runtime_error(file.string() + ": offset " + std::to_string(offset) + ": " + what),
      file_(file),
      offset_(offset) {}

}  // namespace sensornet::mcap

namespace sensornet::mcap::detail {

const char* op_name(std::uint8_t op) {
  switch (op) {
    case kHeader: return "Header";
    case kFooter: return "Footer";
    case kSchema: return "Schema";
    case kChannel: return "Channel";
    case kMessage: return "Message";
    case kChunk: return "Chunk";
    case kMessageIndex: return "MessageIndex";
    case kChunkIndex: return "ChunkIndex";
    case kAttachment: return "Attachment";
    case kAttachmentIndex: return "AttachmentIndex";
    case kStatistics: return "Statistics";
    case kMetadata: return "Metadata";
    case kMetadataIndex: return "MetadataIndex";
    case kSummaryOffset: return "SummaryOffset";
    case kDataEnd: return "DataEnd";
    default: return "unknown";
  }
}

namespace {
struct CrcTable {
  std::array<std::uint32_t, 256> t{};
  CrcTable() {
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
  }
};
}  // namespace

std::uint32_t crc32_update(std::uint32_t state, std::span<const std::uint8_t> data) {
  static const CrcTable table;
  for (const std::uint8_t b : data) state = table.t[(state ^ b) & 0xFFu] ^ (state >> 8);
  return state;
}

void Buffer::string(const std::string& s) {
  u32(static_cast<std::uint32_t>(s.size()));
  bytes_.insert(bytes_.end(), s.begin(), s.end());
}

void Buffer::bytes32(std::span<const std::uint8_t> data) {
  u32(static_cast<std::uint32_t>(data.size()));
  raw(data);
}

void Buffer::string_map(const std::map<std::string, std::string>& map) {
  const std::size_t at = size();
  u32(0);
  for (const auto& [key, value] : map) {
    string(key);
    string(value);
  }
  const auto n = static_cast<std::uint32_t>(size() - at - 4);
  for (int i = 0; i < 4; ++i)
    bytes_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(n >> (8 * i));
}

void Buffer::u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& map) {
  u32(static_cast<std::uint32_t>(map.size() * 10));
  for (const auto& [key, value] : map) {
    u16(key);
    u64(value);
  }
}

void Buffer::patch_u64(std::size_t at, std::uint64_t v) {
  for (std::size_t i = 0; i < 8; ++i) bytes_[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::size_t begin_record(Buffer& buffer, Op op) {
  const std::size_t start = buffer.size();
  buffer.u8(op);
  buffer.u64(0);
  return start;
}

void end_record(Buffer& buffer, std::size_t start) {
  buffer.patch_u64(start + 1, buffer.size() - start - kRecordHeader);
}

std::uint64_t Cursor::le(int n) {
  const auto need = static_cast<std::size_t>(n);
  if (remaining() < need) throw Malformed("record ends inside a fixed-size field");
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < need; ++i) v |= std::uint64_t{data_[pos_ + i]} << (8 * i);
  pos_ += need;
  return v;
}

std::span<const std::uint8_t> Cursor::take(std::uint64_t n, const char* what) {
  if (n > remaining()) {
    throw Malformed(std::string(what) + " of " + std::to_string(n) +
                    " bytes runs past the record (" + std::to_string(remaining()) + " left)");
  }
  auto out = data_.subspan(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return out;
}

std::string Cursor::string(const char* what) {
  const auto s = bytes32(what);
  return {s.begin(), s.end()};
}

std::span<const std::uint8_t> Cursor::bytes32(const char* what) { return take(u32(), what); }
std::span<const std::uint8_t> Cursor::bytes64(const char* what) { return take(u64(), what); }

std::map<std::string, std::string> Cursor::string_map(const char* what) {
  Cursor inner(bytes32(what));
  std::map<std::string, std::string> out;
  while (!inner.done()) {
    std::string key = inner.string(what);
    out[key] = inner.string(what);
  }
  return out;
}

std::map<std::uint16_t, std::uint64_t> Cursor::u16_u64_map(const char* what) {
  Cursor inner(bytes32(what));
  std::map<std::uint16_t, std::uint64_t> out;
  while (!inner.done()) {
    const std::uint16_t key = inner.u16();
    out[key] = inner.u64();
  }
  return out;
}

std::vector<std::uint8_t> compress(Compression compression, int level,
                                   std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> out;
  switch (compression) {
    case Compression::kNone: out.assign(data.begin(), data.end()); return out;
    case Compression::kZstd: {
      out.resize(ZSTD_compressBound(data.size()));
      const std::size_t n = ZSTD_compress(out.data(), out.size(), data.data(), data.size(),
                                          level == 0 ? ZSTD_CLEVEL_DEFAULT : level);
      if (ZSTD_isError(n) != 0u) {
        throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
      }
      out.resize(n);
      return out;
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = data.size();
      prefs.compressionLevel = level;
      out.resize(LZ4F_compressFrameBound(data.size(), &prefs));
      const std::size_t n =
          LZ4F_compressFrame(out.data(), out.size(), data.data(), data.size(), &prefs);
      if (LZ4F_isError(n) != 0u) {
        throw std::runtime_error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
      }
      out.resize(n);
      return out;
    }
  }
  return out;
}

namespace {

struct ZstdDctx {
  ZSTD_DCtx* ctx = ZSTD_createDCtx();
  ~ZstdDctx() { ZSTD_freeDCtx(ctx); }
};
struct Lz4Dctx {
  LZ4F_dctx* ctx = nullptr;
  Lz4Dctx() { (void)LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION); }
  ~Lz4Dctx() { LZ4F_freeDecompressionContext(ctx); }
};

// Streams `data` through the decoder into at most `size` bytes; stops at the first error.
// Returns the bytes produced and whether the stream ended cleanly with all input consumed.
std::pair<std::vector<std::uint8_t>, bool> stream_decompress(const std::string& compression,
                                                             std::span<const std::uint8_t> data,
                                                             std::uint64_t size) {
  // The output grows with what actually decodes (a corrupt size must not allocate gigabytes).
  const auto limit = static_cast<std::size_t>(size);
  std::vector<std::uint8_t> out(
      std::min<std::size_t>(limit, std::max<std::size_t>(1u << 20, 8 * data.size())));
  std::size_t produced = 0;
  bool clean = false;
  auto grow = [&] {
    if (produced == out.size() && out.size() < limit) {
      out.resize(std::min(limit, 2 * out.size()));
    }
  };
  if (compression == "zstd") {
    ZstdDctx d;
    ZSTD_inBuffer in{data.data(), data.size(), 0};
    while (true) {
      grow();
      ZSTD_outBuffer o{out.data() + produced, out.size() - produced, 0};
      const std::size_t r = ZSTD_decompressStream(d.ctx, &o, &in);
      produced += o.pos;
      if (ZSTD_isError(r) != 0u) break;
      if (r == 0) {
        clean = in.pos == in.size;
        break;
      }
      if (o.pos == 0 && (in.pos == in.size || produced == limit)) break;
    }
  } else if (compression == "lz4") {
    Lz4Dctx d;
    if (d.ctx == nullptr) return {{}, false};
    std::size_t consumed = 0;
    while (true) {
      grow();
      std::size_t out_n = out.size() - produced;
      std::size_t in_n = data.size() - consumed;
      const std::size_t r = LZ4F_decompress(d.ctx, out.data() + produced, &out_n,
                                            data.data() + consumed, &in_n, nullptr);
      produced += out_n;
      consumed += in_n;
      if (LZ4F_isError(r) != 0u) break;
      if (r == 0) {
        clean = consumed == data.size();
        break;
      }
      if (out_n == 0 && in_n == 0) break;
    }
  } else if (compression.empty()) {
    out.resize(std::min(limit, data.size()));
    produced = out.size();
    std::copy_n(data.begin(), produced, out.begin());
    clean = data.size() == out.size();
  }
  out.resize(produced);
  return {std::move(out), clean};
}

}  // namespace

std::vector<std::uint8_t> decompress(const std::string& compression,
                                     std::span<const std::uint8_t> data, std::uint64_t size) {
  if (compression != "zstd" && compression != "lz4" && !compression.empty()) {
    throw Malformed("unsupported chunk compression '" + compression + "'");
  }
  if (size > kMaxChunkUncompressed) {
    throw Malformed("chunk declares " + std::to_string(size) + " uncompressed bytes (limit " +
                    std::to_string(kMaxChunkUncompressed) + ")");
  }
  if (compression == "zstd") {
    const unsigned long long content = ZSTD_getFrameContentSize(data.data(), data.size());
    if (content != ZSTD_CONTENTSIZE_UNKNOWN && content != size) {
      throw Malformed("zstd frame holds " +
                      (content == ZSTD_CONTENTSIZE_ERROR ? std::string("no valid frame")
                                                         : std::to_string(content) + " bytes") +
                      ", chunk declares " + std::to_string(size));
    }
    if (content == size) {  // the size is known and checked: one call into the exact buffer
      std::vector<std::uint8_t> out(static_cast<std::size_t>(size));
      const std::size_t n = ZSTD_decompress(out.data(), out.size(), data.data(), data.size());
      if (ZSTD_isError(n) != 0u || n != size) {
        throw Malformed(std::string("zstd chunk data does not decode: ") +
                        (ZSTD_isError(n) != 0u ? ZSTD_getErrorName(n) : "short output"));
      }
      return out;
    }
  }
  auto [out, clean] = stream_decompress(compression, data, size);
  if (!clean || out.size() != size) {
    throw Malformed((compression.empty() ? std::string("uncompressed") : compression) +
                    " chunk data does not decode to the declared " + std::to_string(size) +
                    " bytes (got " + std::to_string(out.size()) + ")");
  }
  return std::move(out);
}

std::vector<std::uint8_t> decompress_prefix(const std::string& compression,
                                            std::span<const std::uint8_t> data,
                                            std::uint64_t size) {
  if (size > kMaxChunkUncompressed) return {};
  return stream_decompress(compression, data, size).first;
}

Header parse_header(std::span<const std::uint8_t> content) {
  Cursor c(content);
  Header h;
  h.profile = c.string("profile");
  h.library = c.string("library");
  return h;
}

Schema parse_schema(std::span<const std::uint8_t> content) {
  Cursor c(content);
  Schema s;
  s.id = c.u16();
  s.name = c.string("schema name");
  s.encoding = c.string("schema encoding");
  const auto data = c.bytes32("schema data");
  s.data.assign(data.begin(), data.end());
  return s;
}

Channel parse_channel(std::span<const std::uint8_t> content) {
  Cursor c(content);
  Channel ch;
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.string("topic");
  ch.message_encoding = c.string("message encoding");
  ch.metadata = c.string_map("channel metadata");
  return ch;
}

Message parse_message(std::span<const std::uint8_t> content) {
  Cursor c(content);
  Message m;
  m.channel_id = c.u16();
  m.sequence = c.u32();
  m.log_time = c.u64();
  m.publish_time = c.u64();
  const auto data = c.take(c.remaining(), "message data");
  m.data.assign(data.begin(), data.end());
  return m;
}

Statistics parse_statistics(std::span<const std::uint8_t> content) {
  Cursor c(content);
  Statistics s;
  s.message_count = c.u64();
  s.schema_count = c.u16();
  s.channel_count = c.u32();
  s.attachment_count = c.u32();
  s.metadata_count = c.u32();
  s.chunk_count = c.u32();
  s.message_start_time = c.u64();
  s.message_end_time = c.u64();
  s.channel_message_counts = c.u16_u64_map("channel message counts");
  return s;
}

ChunkIndex parse_chunk_index(std::span<const std::uint8_t> content) {
  Cursor c(content);
  ChunkIndex ci;
  ci.message_start_time = c.u64();
  ci.message_end_time = c.u64();
  ci.chunk_start_offset = c.u64();
  ci.chunk_length = c.u64();
  ci.message_index_offsets = c.u16_u64_map("message index offsets");
  ci.message_index_length = c.u64();
  ci.compression = c.string("compression");
  ci.compressed_size = c.u64();
  ci.uncompressed_size = c.u64();
  return ci;
}

ChunkRecord parse_chunk(std::span<const std::uint8_t> content, bool allow_short) {
  Cursor c(content);
  ChunkRecord r;
  r.message_start_time = c.u64();
  r.message_end_time = c.u64();
  r.uncompressed_size = c.u64();
  r.uncompressed_crc = c.u32();
  r.compression = c.string("compression");
  r.records_size = c.u64();
  if (allow_short && r.records_size > c.remaining()) {
    r.records = c.take(c.remaining(), "chunk records");
  } else {
    r.records = c.take(r.records_size, "chunk records");
  }
  return r;
}

}  // namespace sensornet::mcap::detail

namespace sensornet::mcap::detail {

void decode_records(std::span<const std::uint8_t> records, DecodedChunk& out, bool allow_short) {
  Cursor c(records);
  while (!c.done()) {
    const std::size_t at = c.pos();
    if (c.remaining() < kRecordHeader) {
      if (allow_short) return;
      throw Malformed("record header at chunk offset " + std::to_string(at) + " is cut short");
    }
    const std::uint8_t op = c.u8();
    const std::uint64_t len = c.u64();
    if (len > c.remaining()) {
      if (allow_short) return;
      throw Malformed(std::string(op_name(op)) + " record at chunk offset " + std::to_string(at) +
                      " runs past the chunk's end");
    }
    const auto content = c.take(len, "record");
    try {
      switch (op) {
        case kSchema: out.schemas.push_back(parse_schema(content)); break;
        case kChannel: out.channels.push_back(parse_channel(content)); break;
        case kMessage: out.messages.push_back(parse_message(content)); break;
        default: break;
      }
    } catch (const Malformed& e) {
      throw Malformed(std::string(op_name(op)) + " record at chunk offset " + std::to_string(at) +
                      ": " + e.what());
    }
  }
}

DecodedChunk decode_chunk(std::span<const std::uint8_t> content) {
  DecodedChunk out;
  out.record = parse_chunk(content);
  const std::vector<std::uint8_t> records =
      decompress(out.record.compression, out.record.records, out.record.uncompressed_size);
  if (out.record.uncompressed_crc != 0) {
    const std::uint32_t crc = crc32(records);
    if (crc != out.record.uncompressed_crc) {
      char text[96];
      std::snprintf(text, sizeof text, "CRC mismatch (stored 0x%08x, computed 0x%08x)",
                    out.record.uncompressed_crc, crc);
      throw Malformed(text);
    }
  }
  decode_records(records, out, false);
  return out;
}

}  // namespace sensornet::mcap::detail

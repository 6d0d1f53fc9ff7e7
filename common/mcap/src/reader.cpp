#include "sensornet/mcap/reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>
#include <system_error>

#include "format.hpp"

namespace sensornet::mcap {

using detail::Malformed;

namespace {

std::ifstream open_file(const std::filesystem::path& file, std::uint64_t& size) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file, std::string("cannot open: ") + std::strerror(errno));
  std::error_code ec;
  size = std::filesystem::file_size(file, ec);
  if (ec) throw Error(file, "cannot stat: " + ec.message());
  return in;
}

std::vector<std::uint8_t> read_at(std::ifstream& in, const std::filesystem::path& file,
                                  std::uint64_t offset, std::uint64_t n) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(n));
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
  if (static_cast<std::uint64_t>(in.gcount()) != n) {
    throw Error(file, offset, "read of " + std::to_string(n) + " bytes failed");
  }
  return out;
}

std::string op_label(std::uint8_t op) {
  char text[48];
  std::snprintf(text, sizeof text, "%s (opcode 0x%02x)", detail::op_name(op), op);
  return text;
}

void count(Statistics& stats, const Message& m) {
  if (stats.message_count == 0) {
    stats.message_start_time = stats.message_end_time = m.log_time;
  } else {
    stats.message_start_time = std::min(stats.message_start_time, m.log_time);
    stats.message_end_time = std::max(stats.message_end_time, m.log_time);
  }
  ++stats.message_count;
  ++stats.channel_message_counts[m.channel_id];
}

// The index entry of the Chunk record at `pos` with content length `len` (no message indexes).
ChunkIndex chunk_index_of(const detail::ChunkRecord& record, std::uint64_t pos, std::uint64_t len) {
  ChunkIndex ci;
  ci.message_start_time = record.message_start_time;
  ci.message_end_time = record.message_end_time;
  ci.chunk_start_offset = pos;
  ci.chunk_length = detail::kRecordHeader + len;
  ci.compression = record.compression;
  ci.compressed_size = record.records_size;
  ci.uncompressed_size = record.uncompressed_size;
  return ci;
}

// One pass from the start of the file, checking framing, chunk CRCs and the data CRC.
// Stops at the first damage and describes it; hands out only complete, verified contents
// (plus the decodable prefix of a chunk cut off by the end of the file).
struct LinearScan {
  const std::filesystem::path& file;
  std::ifstream& in;
  std::uint64_t size;
  std::function<void(const Schema&)> on_schema;
  std::function<void(const Channel&)> on_channel;
  std::function<void(Message&&)> on_message;
  std::function<void(const ChunkIndex&)> on_chunk;

  LinearScan(const std::filesystem::path& file_, std::ifstream& in_, std::uint64_t size_,
             std::function<void(const Schema&)> on_schema_,
             std::function<void(const Channel&)> on_channel_,
             std::function<void(Message&&)> on_message_,
             std::function<void(const ChunkIndex&)> on_chunk_)
      : file(file_),
        in(in_),
        size(size_),
        on_schema(std::move(on_schema_)),
        on_channel(std::move(on_channel_)),
        on_message(std::move(on_message_)),
        on_chunk(std::move(on_chunk_)) {}

  Header header;
  bool complete = false;
  std::optional<std::uint64_t> damage_offset;
  std::string damage_what;  // the damage, without file and offset
  std::string error;        // "file: offset N: what"

  void damage(std::uint64_t offset, const std::string& text) {
    damage_offset = offset;
    damage_what = text;
    error = Error(file, offset, text).what();
  }

  void deliver(detail::DecodedChunk& chunk) {
    for (const Schema& s : chunk.schemas) on_schema(s);
    for (const Channel& c : chunk.channels) on_channel(c);
    for (Message& m : chunk.messages) on_message(std::move(m));
  }

  void run() {
    if (size < detail::kMagic.size()) {
      damage(0, "not an MCAP file: only " + std::to_string(size) + " bytes");
      return;
    }
    const auto magic = read_at(in, file, 0, detail::kMagic.size());
    if (!std::equal(magic.begin(), magic.end(), detail::kMagic.begin())) {
      damage(0, "not an MCAP file: bad magic");
      return;
    }
    std::uint32_t data_crc = detail::crc32_update(0xFFFFFFFFu, magic);
    std::uint64_t pos = detail::kMagic.size();
    bool seen_header = false;
    bool in_summary = false;
    while (true) {
      if (pos == size) {
        damage(pos, std::string("the file ends here, ") +
                        (in_summary ? "inside the summary section" : "inside the data section") +
                        ", without a footer: truncated");
        return;
      }
      if (size - pos < detail::kRecordHeader) {
        damage(pos, "truncated record header (" + std::to_string(size - pos) + " of 9 bytes)");
        return;
      }
      const auto head = read_at(in, file, pos, detail::kRecordHeader);
      detail::Cursor hc(head);
      const std::uint8_t op = hc.u8();
      const std::uint64_t len = hc.u64();
      if (op == 0 || (op > detail::kDataEnd && op < 0x80)) {
        damage(
            pos, "unknown record opcode 0x" + [&] {
              char t[8];
              std::snprintf(t, sizeof t, "%02x", op);
              return std::string(t);
            }() + " (corrupt data)");
        return;
      }
      if (!seen_header && op != detail::kHeader) {
        damage(pos, "the first record is " + op_label(op) + ", not a Header");
        return;
      }
      const std::uint64_t available = size - pos - detail::kRecordHeader;
      if (len > available) {
        std::string what = op_label(op) + " record of " + std::to_string(len) +
                           " bytes runs past the end of the file at offset " +
                           std::to_string(size) + ": truncated";
        if (op == detail::kChunk && !in_summary) {
          what += "; " + std::to_string(recover_partial_chunk(pos, available)) +
                  " messages recovered from the chunk's complete part";
        }
        damage(pos, what);
        return;
      }
      if (op == detail::kChunk && len > detail::kMaxChunkUncompressed) {
        damage(pos, "Chunk record claims " + std::to_string(len) + " bytes (corrupt length)");
        return;
      }
      const auto content = read_at(in, file, pos + detail::kRecordHeader, len);
      try {
        switch (op) {
          case detail::kHeader:
            header = detail::parse_header(content);
            seen_header = true;
            break;
          case detail::kSchema:
            if (!in_summary) on_schema(detail::parse_schema(content));
            break;
          case detail::kChannel:
            if (!in_summary) on_channel(detail::parse_channel(content));
            break;
          case detail::kMessage:
            if (!in_summary) on_message(detail::parse_message(content));
            break;
          case detail::kChunk: {
            if (in_summary) break;
            detail::DecodedChunk chunk = detail::decode_chunk(content);
            const ChunkIndex ci = chunk_index_of(chunk.record, pos, len);
            deliver(chunk);
            on_chunk(ci);
            break;
          }
          case detail::kDataEnd: {
            detail::Cursor c(content);
            const std::uint32_t stored = c.u32();
            const std::uint32_t computed = data_crc ^ 0xFFFFFFFFu;
            if (stored != 0 && stored != computed) {
              char t[96];
              std::snprintf(t, sizeof t,
                            "data section CRC mismatch (stored 0x%08x, computed 0x%08x)", stored,
                            computed);
              damage(pos, t);
              return;
            }
            in_summary = true;
            break;
          }
          case detail::kFooter: {
            if (len != detail::kFooterContent) {
              damage(pos, "Footer record has " + std::to_string(len) + " bytes, not 20");
              return;
            }
            const std::uint64_t end = pos + detail::kRecordHeader + len;
            if (size - end < detail::kMagic.size()) {
              damage(end, "the closing magic is missing or cut short: truncated");
              return;
            }
            const auto tail = read_at(in, file, end, detail::kMagic.size());
            if (!std::equal(tail.begin(), tail.end(), detail::kMagic.begin())) {
              damage(end, "bad closing magic");
              return;
            }
            if (end + detail::kMagic.size() != size) {
              damage(end + detail::kMagic.size(), "unexpected bytes after the closing magic");
              return;
            }
            detail::Cursor fc(content);
            const std::uint64_t summary_start = fc.u64();
            fc.u64();
            const std::uint32_t stored = fc.u32();
            if (summary_start != 0 && stored != 0) {
              if (summary_start > pos) {
                damage(pos, "the Footer's summary start " + std::to_string(summary_start) +
                                " is past the Footer");
                return;
              }
              std::uint32_t crc = detail::crc32_update(
                  0xFFFFFFFFu, read_at(in, file, summary_start, pos - summary_start));
              crc = detail::crc32_update(crc, head);
              crc = detail::crc32_update(crc, std::span(content).first(16)) ^ 0xFFFFFFFFu;
              if (crc != stored) {
                char t[112];
                std::snprintf(t, sizeof t,
                              "summary section CRC mismatch (stored 0x%08x, computed 0x%08x)",
                              stored, crc);
                damage(summary_start, t);
                return;
              }
            }
            complete = true;
            return;
          }
          default: break;  // indexes, attachments, metadata, private records
        }
      } catch (const Malformed& e) {
        damage(pos, op_label(op) + ": " + e.what());
        return;
      }
      if (!in_summary) {
        data_crc = detail::crc32_update(data_crc, head);
        data_crc = detail::crc32_update(data_crc, content);
      }
      pos += detail::kRecordHeader + len;
    }
  }

  // A chunk cut off by the end of the file: its complete leading records, unverified.
  std::size_t recover_partial_chunk(std::uint64_t pos, std::uint64_t available) {
    try {
      const auto content = read_at(in, file, pos + detail::kRecordHeader, available);
      const detail::ChunkRecord record = detail::parse_chunk(content, true);
      const auto records =
          detail::decompress_prefix(record.compression, record.records, record.uncompressed_size);
      detail::DecodedChunk chunk;
      detail::decode_records(records, chunk, true);
      const std::size_t n = chunk.messages.size();
      deliver(chunk);
      return n;
    } catch (const Malformed&) {
      return 0;
    }
  }
};

bool known_op(std::uint8_t op) { return op != 0 && (op <= detail::kDataEnd || op >= 0x80); }

std::uint64_t le64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}

// Opcode and length of the record at `pos`; nullopt when fewer than 9 bytes are left.
std::optional<std::pair<std::uint8_t, std::uint64_t>> record_head(std::ifstream& in,
                                                                  const std::filesystem::path& file,
                                                                  std::uint64_t size,
                                                                  std::uint64_t pos) {
  if (pos > size || size - pos < detail::kRecordHeader) return std::nullopt;
  const auto head = read_at(in, file, pos, detail::kRecordHeader);
  return std::pair{head[0], le64(head.data() + 1)};
}

// A record can start at `pos`: the end of the file, or a known opcode whose length fits.
bool plausible_record(std::ifstream& in, const std::filesystem::path& file, std::uint64_t size,
                      std::uint64_t pos) {
  if (pos == size) return true;
  const auto head = record_head(in, file, size, pos);
  return head && known_op(head->first) && head->second <= size - pos - detail::kRecordHeader;
}

// Chunk content before the compression string's bytes: times, sizes, CRC, string and
// records lengths.
constexpr std::uint64_t kChunkFixed = 8 + 8 + 8 + 4 + 4 + 8;

// Throws Malformed unless the records of a Chunk record's content fill it exactly (a damaged
// length field).
void check_chunk_length(const detail::ChunkRecord& r, std::uint64_t len) {
  if (r.records_size != len - kChunkFixed - r.compression.size()) {
    throw Malformed("its records (" + std::to_string(r.records_size) +
                    " bytes) do not fill the record (" + std::to_string(len) +
                    " bytes): corrupt length");
  }
}

// A Chunk record's content, decoded: its length agrees with its fields, its records decompress
// and match their CRC. Throws Malformed.
detail::DecodedChunk decode_whole_chunk(std::span<const std::uint8_t> content) {
  check_chunk_length(detail::parse_chunk(content, true), content.size());
  return detail::decode_chunk(content);
}

// The Chunk record of content length `len` at `at` is whole (decode_whole_chunk).
bool whole_chunk(std::ifstream& in, const std::filesystem::path& file, std::uint64_t at,
                 std::uint64_t len) {
  try {
    const std::uint64_t prefix = std::min<std::uint64_t>(len, kChunkFixed + 16);
    check_chunk_length(
        detail::parse_chunk(read_at(in, file, at + detail::kRecordHeader, prefix), true), len);
    decode_whole_chunk(read_at(in, file, at + detail::kRecordHeader, len));
    return true;
  } catch (const Malformed&) {
    return false;
  }
}

// The first offset >= `from` holding a whole Chunk record: where reading resumes after bytes
// that are not records (a garbage length, a stretch overwritten).
std::optional<std::uint64_t> find_whole_chunk(std::ifstream& in, const std::filesystem::path& file,
                                              std::uint64_t size, std::uint64_t from) {
  constexpr std::uint64_t kBlock = 1 << 16;
  for (std::uint64_t base = from; base < size && size - base >= detail::kRecordHeader;
       base += kBlock) {
    const auto block = read_at(in, file, base, std::min(kBlock + 8, size - base));
    for (std::uint64_t i = 0; i < kBlock && i + detail::kRecordHeader <= block.size(); ++i) {
      if (block[i] != detail::kChunk) continue;
      const std::uint64_t at = base + i;
      const std::uint64_t len = le64(block.data() + i + 1);
      if (len < kChunkFixed || len > size - at - detail::kRecordHeader ||
          len > detail::kMaxChunkUncompressed) {
        continue;
      }
      if (whole_chunk(in, file, at, len)) return at;
    }
  }
  return std::nullopt;
}

// What a tolerant scan hands out.
struct ScanSink {
  std::function<void(const Schema&)> schema;
  std::function<void(const Channel&)> channel;
  std::function<void(Message&&, bool in_chunk)> message;
  std::function<void(const ChunkIndex&)> chunk;  // a whole chunk; times from its messages
  std::function<void(std::uint64_t, std::string)> damage;
};

// One pass over the data section that skips what is damaged, for files whose summary cannot be
// used. A damaged record is reported and passed over by its length when a record can start
// after it; otherwise (and after bytes that are no record at all) reading resumes at the next
// whole Chunk. Stops at DataEnd or the Footer: returns "" then, else how the file ends.
std::string tolerant_scan(std::ifstream& in, const std::filesystem::path& file, std::uint64_t size,
                          const ScanSink& sink) {
  std::uint64_t pos = detail::kMagic.size();
  std::uint64_t search_from = pos;  // no record starts before this: the last verified end
  const std::string at_end = "the file ends at offset " + std::to_string(size);
  // Reports damage at `at` and moves to `whole`, the next whole chunk; false: there is none.
  auto jump = [&](std::uint64_t at, const std::string& what, std::optional<std::uint64_t> whole) {
    sink.damage(
        at, what + (whole ? "; skipped to the next whole Chunk at offset " + std::to_string(*whole)
                          : "; no whole Chunk after it"));
    if (whole) pos = search_from = *whole;
    return whole.has_value();
  };
  auto resync = [&](std::uint64_t at, const std::string& what) {
    return jump(at, what, find_whole_chunk(in, file, size, std::max(search_from, at + 1)));
  };
  while (true) {
    if (pos == size) return at_end + " after a whole record";
    const auto head = record_head(in, file, size, pos);
    if (!head) return at_end + " inside a record header";
    const auto [op, len] = *head;
    const std::uint64_t available = size - pos - detail::kRecordHeader;
    if (!known_op(op) || len > available ||
        (op == detail::kChunk && len > detail::kMaxChunkUncompressed)) {
      char what[160];
      if (!known_op(op)) {
        std::snprintf(what, sizeof what, "unknown record opcode 0x%02x (corrupt data)", op);
      } else {
        std::snprintf(what, sizeof what, "%s record of %llu bytes %s", op_label(op).c_str(),
                      static_cast<unsigned long long>(len),
                      len > available ? "runs past the end of the file" : "(corrupt length)");
      }
      const auto whole = find_whole_chunk(in, file, size, std::max(search_from, pos + 1));
      const bool cut = known_op(op) && len > available;
      // The end of a file cut inside a record other than a chunk loses no message: no damage.
      if (whole || !cut || op == detail::kChunk) jump(pos, what, whole);
      if (whole) continue;
      return cut ? at_end + " inside " + op_label(op) + " record at offset " + std::to_string(pos)
                 : at_end + "; nothing readable after offset " + std::to_string(pos);
    }
    const std::uint64_t next = pos + detail::kRecordHeader + len;
    const auto content = read_at(in, file, pos + detail::kRecordHeader, len);
    bool verified = false;
    try {
      switch (op) {
        case detail::kSchema: sink.schema(detail::parse_schema(content)); break;
        case detail::kChannel: sink.channel(detail::parse_channel(content)); break;
        case detail::kMessage: sink.message(detail::parse_message(content), false); break;
        case detail::kChunk: {
          detail::DecodedChunk chunk = decode_whole_chunk(content);
          ChunkIndex ci = chunk_index_of(chunk.record, pos, len);
          for (std::size_t i = 0; i < chunk.messages.size(); ++i) {
            const Timestamp t = chunk.messages[i].log_time;
            ci.message_start_time = i == 0 ? t : std::min(ci.message_start_time, t);
            ci.message_end_time = i == 0 ? t : std::max(ci.message_end_time, t);
          }
          for (const Schema& x : chunk.schemas) sink.schema(x);
          for (const Channel& x : chunk.channels) sink.channel(x);
          for (Message& m : chunk.messages) sink.message(std::move(m), true);
          sink.chunk(ci);
          verified = true;
          break;
        }
        case detail::kDataEnd:
        case detail::kFooter: return "";
        default: break;  // the header, indexes, attachments, metadata, private records
      }
    } catch (const Malformed& e) {
      const std::string what = op_label(op) + ": " + e.what();
      // A damaged chunk's length is not vouched for: reading resumes at the next whole chunk
      // after its start, or (none: it was the last) after it when a record can start there.
      if (op == detail::kChunk) {
        search_from = std::max(search_from, pos + detail::kRecordHeader);
        const auto whole = find_whole_chunk(in, file, size, search_from);
        if (whole || !plausible_record(in, file, size, next)) {
          if (!jump(pos, what, whole)) {
            return at_end + "; nothing readable after offset " + std::to_string(pos);
          }
          continue;
        }
        sink.damage(pos, what);
        pos = next;
        continue;
      }
      if (!plausible_record(in, file, size, next)) {
        search_from = std::max(search_from, pos + detail::kRecordHeader);
        if (!resync(pos, what + "; its length leads to no record")) {
          return at_end + "; nothing readable after offset " + std::to_string(pos);
        }
        continue;
      }
      sink.damage(pos, what);
    }
    // Only a verified chunk vouches for its length; after another record a resync may have to
    // look inside it.
    search_from = verified ? next : std::max(search_from, pos + detail::kRecordHeader);
    pos = next;
  }
}

}  // namespace

Reader::Reader(std::filesystem::path file) : file_(std::move(file)) {
  in_ = open_file(file_, size_);
  constexpr std::uint64_t kMagicSize = detail::kMagic.size();
  if (size_ < kMagicSize) {
    throw Error(file_, 0, "not an MCAP file: only " + std::to_string(size_) + " bytes");
  }
  const auto magic = read_at(in_, file_, 0, kMagicSize);
  if (!std::equal(magic.begin(), magic.end(), detail::kMagic.begin())) {
    throw Error(file_, 0, "not an MCAP file: bad magic");
  }
  // The file's own ending is what a killed recorder or a bad disk takes first: without it the
  // data section is scanned, chunk by chunk.
  std::string reason;
  try {
    open_summary();
  } catch (const Error& e) {
    reason = e.what();
  }
  if (indexed_) return;
  schemas_.clear();
  channels_.clear();
  chunk_indexes_.clear();
  const std::string ended = scan();
  if (!reason.empty() || !ended.empty()) {
    notice_ = (reason.empty() ? file_.string() + ": no summary" : reason) + "; scanned" +
              (ended.empty() ? "" : " (" + ended + ")");
  }
}

void Reader::open_summary() {
  constexpr std::uint64_t kMagicSize = detail::kMagic.size();
  if (size_ - kMagicSize < detail::kRecordHeader) {
    throw Error(file_, kMagicSize, "truncated: no Header record");
  }
  {
    const auto head = read_at(in_, file_, kMagicSize, detail::kRecordHeader);
    detail::Cursor c(head);
    const std::uint8_t op = c.u8();
    const std::uint64_t len = c.u64();
    if (op != detail::kHeader) {
      throw Error(file_, kMagicSize, "the first record is " + op_label(op) + ", not a Header");
    }
    if (len > size_ - kMagicSize - detail::kRecordHeader) {
      throw Error(file_, kMagicSize, "truncated Header record");
    }
    try {
      header_ = detail::parse_header(read_at(in_, file_, kMagicSize + detail::kRecordHeader, len));
    } catch (const Malformed& e) {
      throw Error(file_, kMagicSize, std::string("malformed Header: ") + e.what());
    }
  }

  constexpr std::uint64_t kTail = detail::kRecordHeader + detail::kFooterContent + kMagicSize;
  const std::string truncated = "no footer (truncated, or its writer was killed)";
  if (size_ < 2 * kMagicSize + kTail - kMagicSize) throw Error(file_, size_, truncated);
  const std::uint64_t footer_pos = size_ - kTail;
  const auto tail = read_at(in_, file_, footer_pos, kTail);
  if (!std::equal(tail.end() - static_cast<std::ptrdiff_t>(kMagicSize), tail.end(),
                  detail::kMagic.begin())) {
    throw Error(file_, size_, truncated);
  }
  detail::Cursor fc(tail);
  const std::uint8_t op = fc.u8();
  const std::uint64_t len = fc.u64();
  if (op != detail::kFooter || len != detail::kFooterContent) {
    throw Error(file_, footer_pos, "no Footer record before the closing magic");
  }
  const std::uint64_t summary_start = fc.u64();
  const std::uint64_t summary_offset_start = fc.u64();
  const std::uint32_t summary_crc = fc.u32();

  if (summary_start == 0) return;  // no summary by design: scanned
  if (summary_start < kMagicSize || summary_start > footer_pos ||
      (summary_offset_start != 0 &&
       (summary_offset_start < summary_start || summary_offset_start > footer_pos))) {
    throw Error(
        file_, footer_pos,
        "Footer points outside the file (summary at " + std::to_string(summary_start) + ")");
  }
  if (summary_crc != 0) {
    const std::uint64_t crc_end = footer_pos + detail::kRecordHeader + 16;
    const auto bytes = read_at(in_, file_, summary_start, crc_end - summary_start);
    const std::uint32_t computed = detail::crc32(bytes);
    if (computed != summary_crc) {
      char t[112];
      std::snprintf(t, sizeof t, "summary section CRC mismatch (stored 0x%08x, computed 0x%08x)",
                    summary_crc, computed);
      throw Error(file_, summary_start, t);
    }
  }
  read_summary(summary_start, summary_offset_start != 0 ? summary_offset_start : footer_pos);
}

void Reader::read_summary(std::uint64_t summary_start, std::uint64_t summary_end) {
  bool have_stats = false;
  std::uint64_t pos = summary_start;
  while (pos < summary_end) {
    if (summary_end - pos < detail::kRecordHeader) {
      throw Error(file_, pos, "summary record header cut short");
    }
    const auto head = read_at(in_, file_, pos, detail::kRecordHeader);
    detail::Cursor hc(head);
    const std::uint8_t op = hc.u8();
    const std::uint64_t len = hc.u64();
    if (len > summary_end - pos - detail::kRecordHeader) {
      throw Error(file_, pos, op_label(op) + " record runs past the summary section");
    }
    const auto content = read_at(in_, file_, pos + detail::kRecordHeader, len);
    try {
      switch (op) {
        case detail::kSchema: {
          Schema s = detail::parse_schema(content);
          schemas_[s.id] = std::move(s);
          break;
        }
        case detail::kChannel: {
          Channel c = detail::parse_channel(content);
          channels_[c.id] = std::move(c);
          break;
        }
        case detail::kStatistics:
          stats_ = detail::parse_statistics(content);
          have_stats = true;
          break;
        case detail::kChunkIndex: {
          ChunkIndex ci = detail::parse_chunk_index(content);
          if (ci.chunk_start_offset < detail::kMagic.size() || ci.chunk_length > summary_start ||
              ci.chunk_start_offset > summary_start - ci.chunk_length) {
            throw Malformed("points outside the data section (chunk at " +
                            std::to_string(ci.chunk_start_offset) + ")");
          }
          chunk_indexes_.push_back(std::move(ci));
          break;
        }
        default: break;
      }
    } catch (const Malformed& e) {
      throw Error(file_, pos, "malformed " + op_label(op) + ": " + e.what());
    }
    pos += detail::kRecordHeader + len;
  }
  // Without statistics the counts need every message: the constructor scans.
  indexed_ = have_stats;
}

std::string Reader::scan() {
  Statistics stats;
  const std::string ended = tolerant_scan(
      in_, file_, size_,
      ScanSink{[&](const Schema& x) { schemas_[x.id] = x; },
               [&](const Channel& x) { channels_[x.id] = x; },
               [&](Message&& m, bool in_chunk) {
                 count(stats, m);
                 loose_messages_ = loose_messages_ || !in_chunk;
               },
               [&](const ChunkIndex& ci) { chunk_indexes_.push_back(ci); },
               [&](std::uint64_t at, std::string what) { add_damage(at, std::move(what)); }});
  stats.schema_count = static_cast<std::uint16_t>(schemas_.size());
  stats.channel_count = static_cast<std::uint32_t>(channels_.size());
  stats.chunk_count = static_cast<std::uint32_t>(chunk_indexes_.size());
  stats_ = stats;
  indexed_ = false;
  return ended;
}

void Reader::add_damage(std::uint64_t offset, std::string what) {
  if (std::any_of(damage_.begin(), damage_.end(),
                  [&](const Damage& d) { return d.offset == offset; })) {
    return;
  }
  damage_.push_back(Damage{offset, std::move(what)});
}

std::string Reader::describe(const Damage& damage) const {
  return Error(file_, damage.offset, damage.what).what();
}

void Reader::for_each_message(const ReadOptions& options, const MessageCallback& callback) {
  std::set<std::uint16_t> wanted;
  for (const auto& [id, channel] : channels_) {
    if (options.topics.empty() || std::find(options.topics.begin(), options.topics.end(),
                                            channel.topic) != options.topics.end()) {
      wanted.insert(id);
    }
  }
  if (wanted.empty()) return;
  auto keep = [&](const Message& m) {
    return m.log_time >= options.start && m.log_time <= options.end &&
           (options.topics.empty() || wanted.count(m.channel_id) > 0);
  };

  // Messages outside chunks (a writer without chunking): one linear pass. A scanned file's
  // whole chunks are read through the chunk indexes its scan made.
  if (loose_messages_ || (indexed_ && chunk_indexes_.empty() && stats_.message_count > 0)) {
    std::vector<Message> messages;
    tolerant_scan(
        in_, file_, size_,
        ScanSink{[](const Schema&) {}, [](const Channel&) {},
                 [&](Message&& m, bool) {
                   if (keep(m)) messages.push_back(std::move(m));
                 },
                 [](const ChunkIndex&) {},
                 [&](std::uint64_t at, std::string what) { add_damage(at, std::move(what)); }});
    std::stable_sort(messages.begin(), messages.end(),
                     [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
    for (const Message& m : messages) {
      if (!callback(m)) return;
    }
    return;
  }

  std::vector<const ChunkIndex*> chunks;
  for (const ChunkIndex& ci : chunk_indexes_) {
    if (ci.message_end_time < options.start || ci.message_start_time > options.end) continue;
    if (!options.topics.empty() && !ci.message_index_offsets.empty() &&
        std::none_of(ci.message_index_offsets.begin(), ci.message_index_offsets.end(),
                     [&](const auto& entry) { return wanted.count(entry.first) > 0; })) {
      continue;
    }
    chunks.push_back(&ci);
  }
  std::stable_sort(chunks.begin(), chunks.end(), [](const ChunkIndex* a, const ChunkIndex* b) {
    return a->message_start_time < b->message_start_time;
  });

  struct Pending {
    Timestamp time;
    std::uint64_t order;
    Message message;
  };
  auto later = [](const Pending& a, const Pending& b) {
    return a.time != b.time ? a.time > b.time : a.order > b.order;
  };
  std::vector<Pending> heap;
  std::uint64_t order = 0;
  std::size_t next = 0;
  auto load = [&](const ChunkIndex& ci) {
    const std::uint64_t at = ci.chunk_start_offset;
    const auto record = read_at(in_, file_, at, ci.chunk_length);
    detail::Cursor c(record);
    const std::uint8_t op = c.u8();
    const std::uint64_t len = c.u64();
    if (op != detail::kChunk || len != ci.chunk_length - detail::kRecordHeader) {
      add_damage(at, "the chunk index points at " + op_label(op) + " of " + std::to_string(len) +
                         " bytes, not at a Chunk of its length");
      return;
    }
    try {
      detail::DecodedChunk chunk = detail::decode_chunk(c.take(len, "chunk"));
      for (Message& m : chunk.messages) {
        if (!keep(m)) continue;
        const Timestamp t = m.log_time;
        heap.push_back(Pending{t, order++, std::move(m)});
        std::push_heap(heap.begin(), heap.end(), later);
      }
    } catch (const Malformed& e) {
      add_damage(at, std::string("Chunk: ") + e.what());
    }
  };
  while (true) {
    while (next < chunks.size() &&
           (heap.empty() || chunks[next]->message_start_time <= heap.front().time)) {
      load(*chunks[next++]);
    }
    if (heap.empty()) break;
    std::pop_heap(heap.begin(), heap.end(), later);
    Pending p = std::move(heap.back());
    heap.pop_back();
    if (!callback(p.message)) return;
  }
}

std::vector<Message> Reader::read_messages(const ReadOptions& options) {
  std::vector<Message> out;
  for_each_message(options, [&](const Message& m) {
    out.push_back(m);
    return true;
  });
  return out;
}

RecoverResult recover(const std::filesystem::path& file,
                      const std::function<void(const Message&)>& callback) {
  std::uint64_t size = 0;
  std::ifstream in = open_file(file, size);
  RecoverResult result;
  LinearScan s{file,
               in,
               size,
               [&](const Schema& x) { result.schemas[x.id] = x; },
               [&](const Channel& x) { result.channels[x.id] = x; },
               [&](Message&& m) {
                 count(result.statistics, m);
                 if (callback) callback(m);
               },
               [&](const ChunkIndex& ci) {
                 ++result.statistics.chunk_count;
                 ++result.chunk_compressions[ci.compression];
               }};
  s.run();
  result.header = s.header;
  result.statistics.schema_count = static_cast<std::uint16_t>(result.schemas.size());
  result.statistics.channel_count = static_cast<std::uint32_t>(result.channels.size());
  result.complete = s.complete;
  result.damage_offset = s.damage_offset;
  result.error = s.error;
  return result;
}

}  // namespace sensornet::mcap

// MCAP reader on recordings without their ending or with a damaged chunk (issue 17): each file
// is made here from a recording our writer wrote, then cut, stripped or overwritten. The reader
// scans what has no usable summary, skips a damaged chunk and names it, and reads every other
// message, in log-time order.

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "mcap_test_util.hpp"

namespace sensornet::mcap {
namespace {

using test::has;
using test::make_recording;
using test::read_file;
using test::Recording;
using test::same;
using test::ScratchDir;
using test::write_file;
using test::write_recording;

constexpr std::size_t kFooterAndMagic = 9 + 20 + 8;

// The recording's messages outside `victim`'s time range (no jitter: a chunk holds one range).
std::vector<Message> all_but(const Recording& r, const ChunkIndex* victim) {
  std::vector<Message> out;
  for (const Message& m : r.messages) {
    if (victim == nullptr || m.log_time < victim->message_start_time ||
        m.log_time > victim->message_end_time) {
      out.push_back(m);
    }
  }
  return out;
}

void expect_messages(const std::vector<Message>& got, const std::vector<Message>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(same(got[i], want[i])) << i;
}

void put_u64(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i)
    bytes[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

class McapDamage : public ::testing::TestWithParam<Compression> {
 protected:
  void SetUp() override {
    WriterOptions options;
    options.compression = GetParam();
    options.chunk_size = 4 * 1024;
    write_recording(file_, r_, options);
    bytes_ = read_file(file_);
    const Reader intact(file_);
    chunks_ = intact.chunk_indexes();
    ASSERT_GE(chunks_.size(), 8u);
  }
  // Writes `bytes` as `name` (optionally without its footer and closing magic) and opens it.
  Reader open(const std::string& name, std::vector<std::uint8_t> bytes, bool strip_footer) {
    if (strip_footer) bytes.resize(bytes.size() - kFooterAndMagic);
    write_file(dir_ / name, bytes.data(), bytes.size());
    return Reader(dir_ / name);
  }
  // A chunk in the middle of the file.
  const ChunkIndex& middle() const { return chunks_[chunks_.size() / 2]; }

  ScratchDir dir_{"damage"};
  std::filesystem::path file_ = dir_ / "rec.mcap";
  Recording r_ = make_recording(900, 3, /*jitter=*/false);
  std::vector<std::uint8_t> bytes_;
  std::vector<ChunkIndex> chunks_;
};

TEST_P(McapDamage, CutInsideAChunkBetweenChunksAndInsideTheSummary) {
  const ChunkIndex& c = middle();
  std::uint64_t summary_at = 0;  // the Footer's summary start
  for (int i = 0; i < 8; ++i) {
    summary_at |=
        std::uint64_t{bytes_[bytes_.size() - kFooterAndMagic + 9 + static_cast<std::size_t>(i)]}
        << (8 * i);
  }
  struct Cut {
    std::uint64_t at;
    std::size_t messages;                 // read
    std::optional<std::uint64_t> damage;  // the chunk skipped
    std::string ends;                     // in the notice
  };
  std::size_t before = 0;  // messages of the chunks before `c`
  for (const Message& m : r_.messages) before += m.log_time < c.message_start_time;
  const std::size_t in_c = r_.messages.size() - all_but(r_, &c).size();
  const Cut cuts[] = {
      {c.chunk_start_offset + c.chunk_length / 2, before, c.chunk_start_offset,
       "inside Chunk (opcode 0x06) record at offset " + std::to_string(c.chunk_start_offset)},
      {c.chunk_start_offset, before, std::nullopt, "after a whole record"},
      {c.chunk_start_offset + c.chunk_length, before + in_c, std::nullopt, "after a whole record"},
      {summary_at + 40, r_.messages.size(), std::nullopt, ""},  // the scan stops at DataEnd
      {bytes_.size() - 3, r_.messages.size(), std::nullopt, ""},
  };
  for (const Cut& cut : cuts) {
    SCOPED_TRACE("cut at " + std::to_string(cut.at));
    Reader reader = open(
        "cut.mcap", {bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(cut.at)}, false);
    EXPECT_FALSE(reader.indexed());
    EXPECT_TRUE(has(reader.notice(), (dir_ / "cut.mcap").string() + ": offset " +
                                         std::to_string(cut.at) + ": no footer"))
        << reader.notice();
    EXPECT_TRUE(has(reader.notice(), "; scanned")) << reader.notice();
    if (!cut.ends.empty()) {
      EXPECT_TRUE(has(reader.notice(),
                      "the file ends at offset " + std::to_string(cut.at) + " " + cut.ends))
          << reader.notice();
    }
    const std::vector<Message> got = reader.read_messages();
    expect_messages(got, {r_.messages.begin(),
                          r_.messages.begin() + static_cast<std::ptrdiff_t>(cut.messages)});
    EXPECT_EQ(reader.statistics().message_count, cut.messages);
    if (cut.damage) {
      ASSERT_EQ(reader.damage().size(), 1u);
      EXPECT_EQ(reader.damage()[0].offset, *cut.damage);
      EXPECT_TRUE(has(reader.damage()[0].what, "runs past the end of the file"))
          << reader.damage()[0].what;
    } else {
      EXPECT_TRUE(reader.damage().empty()) << reader.describe(reader.damage()[0]);
    }
  }
}

TEST_P(McapDamage, FooterRemovedIsScannedWhole) {
  Reader reader = open("nofooter.mcap", bytes_, true);
  EXPECT_FALSE(reader.indexed());
  EXPECT_TRUE(has(reader.notice(), "no footer")) << reader.notice();
  EXPECT_EQ(reader.statistics().message_count, r_.messages.size());
  EXPECT_EQ(reader.chunk_indexes().size(), chunks_.size());
  EXPECT_EQ(reader.channels().size(), r_.channels.size());
  expect_messages(reader.read_messages(), r_.messages);
  EXPECT_TRUE(reader.damage().empty());
  // The scanned file's chunks are read like an indexed file's: a time range.
  ReadOptions range;
  range.start = r_.messages[100].log_time;
  range.end = r_.messages[199].log_time;
  expect_messages(reader.read_messages(range),
                  {r_.messages.begin() + 100, r_.messages.begin() + 200});
}

TEST_P(McapDamage, WrongSummaryCrcReadsEveryMessage) {
  auto bytes = bytes_;
  bytes[bytes.size() - 8 - 1] ^= 0x01;  // the Footer's summary CRC
  Reader reader = open("crc.mcap", bytes, false);
  EXPECT_FALSE(reader.indexed());
  EXPECT_TRUE(has(reader.notice(), "summary section CRC mismatch")) << reader.notice();
  expect_messages(reader.read_messages(), r_.messages);
  EXPECT_TRUE(reader.damage().empty());
}

TEST_P(McapDamage, FlippedByteInAMiddleChunkSkipsExactlyThatChunk) {
  const ChunkIndex& c = middle();
  auto bytes = bytes_;
  bytes[c.chunk_start_offset + c.chunk_length - 20] ^= 0x5A;
  for (const bool strip : {false, true}) {
    SCOPED_TRACE(strip ? "footer removed" : "summary whole");
    Reader reader = open(strip ? "flip_nofooter.mcap" : "flip.mcap", bytes, strip);
    EXPECT_EQ(reader.indexed(), !strip);
    expect_messages(reader.read_messages(), all_but(r_, &c));
    ASSERT_EQ(reader.damage().size(), 1u);
    EXPECT_EQ(reader.damage()[0].offset, c.chunk_start_offset);
    EXPECT_TRUE(has(reader.describe(reader.damage()[0]),
                    ": offset " + std::to_string(c.chunk_start_offset) + ": Chunk"))
        << reader.describe(reader.damage()[0]);
    if (GetParam() == Compression::kNone) {
      EXPECT_TRUE(has(reader.damage()[0].what, "CRC mismatch")) << reader.damage()[0].what;
    }
  }
}

TEST_P(McapDamage, GarbageChunkLengthResynchronisesAtTheNextChunk) {
  const ChunkIndex& c = middle();
  // Past the end of the file, and inside it but pointing into the next chunk's data.
  for (const std::uint64_t garbage : {std::uint64_t{0x4141414141414141}, c.chunk_length + 100}) {
    auto bytes = bytes_;
    put_u64(bytes, c.chunk_start_offset + 1, garbage);
    for (const bool strip : {false, true}) {
      SCOPED_TRACE(std::to_string(garbage) + (strip ? ", footer removed" : ", summary whole"));
      Reader reader = open("len.mcap", bytes, strip);
      EXPECT_EQ(reader.indexed(), !strip);
      expect_messages(reader.read_messages(), all_but(r_, &c));
      ASSERT_EQ(reader.damage().size(), 1u);
      EXPECT_EQ(reader.damage()[0].offset, c.chunk_start_offset);
      if (strip) {
        const ChunkIndex& next = chunks_[chunks_.size() / 2 + 1];
        EXPECT_TRUE(has(reader.damage()[0].what, "skipped to the next whole Chunk at offset " +
                                                     std::to_string(next.chunk_start_offset)))
            << reader.damage()[0].what;
      }
    }
  }
}

TEST_P(McapDamage, TwoDamagedChunksAndACutAllReported) {
  auto bytes = bytes_;
  const ChunkIndex& a = chunks_[1];
  const ChunkIndex& b = chunks_[4];
  bytes[a.chunk_start_offset + a.chunk_length - 30] ^= 0xFF;
  bytes[b.chunk_start_offset + 9 + 20] ^= 0x10;  // the chunk's uncompressed size
  const ChunkIndex& last = chunks_.back();
  bytes.resize(last.chunk_start_offset + last.chunk_length / 2);
  Reader reader = open("many.mcap", bytes, false);
  ASSERT_EQ(reader.damage().size(), 3u);
  EXPECT_EQ(reader.damage()[0].offset, a.chunk_start_offset);
  EXPECT_EQ(reader.damage()[1].offset, b.chunk_start_offset);
  EXPECT_EQ(reader.damage()[2].offset, last.chunk_start_offset);
  std::vector<Message> want;
  for (const Message& m : all_but(r_, &a)) {
    const bool in_b = m.log_time >= b.message_start_time && m.log_time <= b.message_end_time;
    const bool in_last = m.log_time >= last.message_start_time;
    if (!in_b && !in_last) want.push_back(m);
  }
  expect_messages(reader.read_messages(), want);
}

TEST(McapDamageScan, NotMcapStillThrowsNamingTheFile) {
  const ScratchDir dir("notmcap");
  std::vector<std::uint8_t> bytes(4096, 0x42);
  write_file(dir / "junk.mcap", bytes.data(), bytes.size());
  try {
    Reader reader(dir / "junk.mcap");
    FAIL() << "junk opened";
  } catch (const Error& e) {
    EXPECT_TRUE(has(e.what(), "junk.mcap: offset 0: not an MCAP file")) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(All, McapDamage, test::kCompressions, test::compression_case);

}  // namespace
}  // namespace sensornet::mcap

// MCAP writer/reader: round trips, ordering, statistics, split files, damage and recovery.

#include <gtest/gtest.h>

#include <optional>
#include <set>
#include <string>

#include "mcap_test_util.hpp"

namespace sensornet::mcap {
namespace {

using test::make_recording;
using test::read_file;
using test::Recording;
using test::same;
using test::ScratchDir;
using test::time_ordered;
using test::write_file;
using test::write_recording;

class McapCompression : public ::testing::TestWithParam<Compression> {};

TEST_P(McapCompression, RoundTripIsByteExact) {
  const ScratchDir dir("rt");
  const auto file = dir / "rt.mcap";
  const Recording r = make_recording(3000, 7, /*jitter=*/false);
  WriterOptions options;
  options.compression = GetParam();
  options.chunk_size = 16 * 1024;
  options.profile = "sensornet";
  write_recording(file, r, options);

  Reader reader(file);
  EXPECT_TRUE(reader.indexed());
  EXPECT_EQ(reader.header().profile, "sensornet");
  EXPECT_EQ(reader.header().library.rfind("sensornet ", 0), 0u);
  ASSERT_EQ(reader.schemas().size(), r.schemas.size());
  for (const Schema& s : r.schemas) {
    const Schema& got = reader.schemas().at(s.id);
    EXPECT_EQ(got.name, s.name);
    EXPECT_EQ(got.encoding, "omgidl");
    EXPECT_EQ(got.data, s.data);
  }
  ASSERT_EQ(reader.channels().size(), r.channels.size());
  for (const Channel& c : r.channels) {
    const Channel& got = reader.channels().at(c.id);
    EXPECT_EQ(got.topic, c.topic);
    EXPECT_EQ(got.schema_id, c.schema_id);
    EXPECT_EQ(got.message_encoding, "cdr");
    EXPECT_EQ(got.metadata, c.metadata);
  }
  EXPECT_GT(reader.chunk_indexes().size(), 10u);
  for (const ChunkIndex& ci : reader.chunk_indexes()) {
    EXPECT_EQ(ci.compression, compression_name(GetParam()));
    if (GetParam() != Compression::kNone) {
      EXPECT_LT(ci.compressed_size, ci.uncompressed_size);
    }
  }
  const std::vector<Message> got = reader.read_messages();
  ASSERT_EQ(got.size(), r.messages.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_TRUE(same(got[i], r.messages[i])) << "message " << i;
  }

  // The linear scan agrees and finds the file intact (data CRC, chunk CRCs, footer).
  std::size_t n = 0;
  const RecoverResult rec = recover(file, [&](const Message& m) {
    EXPECT_TRUE(same(m, r.messages[n])) << "message " << n;
    ++n;
  });
  EXPECT_TRUE(rec.complete) << rec.error;
  EXPECT_EQ(n, r.messages.size());
  EXPECT_EQ(rec.statistics.chunk_count, reader.statistics().chunk_count);
}

INSTANTIATE_TEST_SUITE_P(All, McapCompression, test::kCompressions, test::compression_case);

TEST(McapWriter, StatisticsAreCorrect) {
  const test::ScratchDir dir("stats");
  const auto file = dir / "s.mcap";
  const Recording r = make_recording(1234, 5, /*jitter=*/true);
  WriterOptions options;
  options.chunk_size = 8 * 1024;
  write_recording(file, r, options);
  Reader reader(file);
  const Statistics& s = reader.statistics();
  EXPECT_EQ(s.message_count, 1234u);
  EXPECT_EQ(s.schema_count, 3u);
  EXPECT_EQ(s.channel_count, 5u);
  EXPECT_EQ(s.chunk_count, reader.chunk_indexes().size());
  Timestamp lo = r.messages[0].log_time;
  Timestamp hi = lo;
  std::map<std::uint16_t, std::uint64_t> counts;
  for (const Message& m : r.messages) {
    lo = std::min(lo, m.log_time);
    hi = std::max(hi, m.log_time);
    ++counts[m.channel_id];
  }
  EXPECT_EQ(s.message_start_time, lo);
  EXPECT_EQ(s.message_end_time, hi);
  EXPECT_EQ(s.channel_message_counts, counts);
}

TEST(McapWriter, ManyChannelsAndTopicFilter) {
  const test::ScratchDir dir("many");
  const auto file = dir / "m.mcap";
  const Recording r = make_recording(2000, 400, /*jitter=*/false);
  WriterOptions options;
  options.chunk_size = 32 * 1024;
  write_recording(file, r, options);
  Reader reader(file);
  ASSERT_EQ(reader.channels().size(), 400u);
  ReadOptions only;
  only.topics = {"sensornet/topic_3", "sensornet/topic_399"};
  const auto got = reader.read_messages(only);
  std::vector<Message> want;
  for (const Message& m : r.messages) {
    if (m.channel_id == 4 || m.channel_id == 400) want.push_back(m);
  }
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(same(got[i], want[i]));
  ReadOptions none;
  none.topics = {"no/such/topic"};
  EXPECT_TRUE(reader.read_messages(none).empty());
}

TEST(McapReader, TimeOrderedAcrossChunksAndTimeRange) {
  const test::ScratchDir dir("order");
  const auto file = dir / "o.mcap";
  // Jittered log times (up to +-40 ms around a 10 ms step) in small chunks: chunks overlap in time.
  const Recording r = make_recording(2500, 4, /*jitter=*/true);
  WriterOptions options;
  options.chunk_size = 2 * 1024;
  write_recording(file, r, options);
  Reader reader(file);
  ASSERT_GT(reader.chunk_indexes().size(), 50u);
  const auto want = time_ordered(r.messages);
  const auto got = reader.read_messages();
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(same(got[i], want[i])) << i;

  ReadOptions range;
  range.start = want[700].log_time;
  range.end = want[1500].log_time;
  const auto part = reader.read_messages(range);
  std::vector<Message> part_want;
  for (const Message& m : want) {
    if (m.log_time >= range.start && m.log_time <= range.end) part_want.push_back(m);
  }
  ASSERT_EQ(part.size(), part_want.size());
  for (std::size_t i = 0; i < part.size(); ++i) EXPECT_TRUE(same(part[i], part_want[i]));

  // Stopping early.
  std::size_t seen = 0;
  reader.for_each_message({}, [&](const Message&) { return ++seen < 10; });
  EXPECT_EQ(seen, 10u);
}

TEST(McapWriter, EmptyFileAndErrors) {
  const ScratchDir dir("empty");
  {
    Writer w(dir / "e.mcap");
    w.close();
  }
  Reader reader(dir / "e.mcap");
  EXPECT_EQ(reader.statistics().message_count, 0u);
  EXPECT_TRUE(reader.read_messages().empty());
  EXPECT_TRUE(recover(dir / "e.mcap").complete);

  Writer w(dir / "w.mcap");
  EXPECT_THROW(w.write(1, 0, 0, 0, {}), std::invalid_argument);
  EXPECT_THROW(w.add_channel(9, "t", "cdr"), std::invalid_argument);
  EXPECT_THROW(Writer(dir / "no" / "such" / "dir.mcap"), Error);
  try {
    Reader bad(dir / "missing.mcap");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.mcap"), std::string::npos);
  }
  write_file(dir / "text.mcap", reinterpret_cast<const std::uint8_t*>("hello, world"), 12);
  try {
    Reader bad(dir / "text.mcap");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.offset(), 0u);
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos) << e.what();
  }
}

TEST(McapWriter, FlushedMessagesSurviveACrash) {
  const ScratchDir dir("flush");
  const Recording r = make_recording(40, 2, /*jitter=*/false);
  WriterOptions options;
  options.chunk_size = 1024 * 1024;  // nothing would reach the disk before close() otherwise
  Writer w(dir / "live.mcap", options);
  for (const Schema& s : r.schemas) w.add_schema(s.name, s.encoding, s.data);
  for (const Channel& c : r.channels) {
    w.add_channel(c.schema_id, c.topic, c.message_encoding, c.metadata);
  }
  for (std::size_t i = 0; i < 25; ++i) w.write(r.messages[i]);
  w.flush();
  for (std::size_t i = 25; i < 40; ++i) w.write(r.messages[i]);
  // The file as a crash would leave it: the writer never closed.
  const auto bytes = read_file(dir / "live.mcap");
  write_file(dir / "crashed.mcap", bytes.data(), bytes.size());
  std::vector<Message> got;
  const RecoverResult rec =
      recover(dir / "crashed.mcap", [&](const Message& m) { got.push_back(m); });
  EXPECT_FALSE(rec.complete);
  EXPECT_EQ(rec.damage_offset, bytes.size()) << rec.error;
  EXPECT_NE(rec.error.find("without a footer"), std::string::npos) << rec.error;
  ASSERT_EQ(got.size(), 25u);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(same(got[i], r.messages[i]));
  EXPECT_EQ(rec.channels.size(), 2u);
  w.close();
  EXPECT_EQ(Reader(dir / "live.mcap").read_messages().size(), 40u);
}

TEST(McapSplitWriter, BySizeAndByDuration) {
  const ScratchDir dir("split");
  const Recording r = make_recording(3000, 3, /*jitter=*/false);
  WriterOptions options;
  options.chunk_size = 4 * 1024;
  for (const bool by_size : {true, false}) {
    SplitOptions split;
    if (by_size) {
      split.max_bytes = 64 * 1024;
    } else {
      split.max_duration_ns = 5'000'000'000;  // 5 s of the 30 s recording
    }
    SplitWriter w(dir / (by_size ? "size.mcap" : "time"), options, split);
    for (const Schema& s : r.schemas) {
      w.add_schema(s.name, s.encoding, std::string(s.data.begin(), s.data.end()));
    }
    for (const Channel& c : r.channels) {
      w.add_channel(c.schema_id, c.topic, c.message_encoding, c.metadata);
    }
    for (const Message& m : r.messages) {
      w.write(m.channel_id, m.sequence, m.log_time, m.publish_time, m.data);
    }
    w.close();
    const auto files = w.files();
    if (by_size) {
      EXPECT_GE(files.size(), 5u);
      EXPECT_EQ(files[0].filename(), "size_0.mcap");
    } else {
      EXPECT_EQ(files.size(), 6u);
      EXPECT_EQ(files[1].filename(), "time_1.mcap");
    }
    std::vector<Message> all;
    for (const auto& f : files) {
      Reader reader(f);
      EXPECT_EQ(reader.channels().size(), 3u) << f;
      EXPECT_EQ(reader.schemas().size(), 3u) << f;
      if (by_size) {
        EXPECT_LT(reader.file_size(), split.max_bytes + 2 * options.chunk_size + 4096) << f;
      } else {
        EXPECT_LT(reader.statistics().message_end_time - reader.statistics().message_start_time,
                  split.max_duration_ns)
            << f;
      }
      for (Message& m : reader.read_messages()) all.push_back(std::move(m));
    }
    ASSERT_EQ(all.size(), r.messages.size());
    for (std::size_t i = 0; i < all.size(); ++i) ASSERT_TRUE(same(all[i], r.messages[i]));
  }
}

// Where each message's record ends in an uncompressed file (payloads carry a unique tag).
std::vector<std::uint64_t> message_ends(const std::vector<std::uint8_t>& bytes,
                                        const Recording& r) {
  std::vector<std::uint64_t> ends;
  auto from = bytes.begin();
  for (const Message& m : r.messages) {
    const auto at = std::search(from, bytes.end(), m.data.begin(), m.data.end());
    EXPECT_NE(at, bytes.end());
    ends.push_back(static_cast<std::uint64_t>(at - bytes.begin()) + m.data.size());
    from = at + static_cast<std::ptrdiff_t>(m.data.size());
  }
  return ends;
}

TEST_P(McapCompression, TruncatedFilesRecoverEveryCompleteMessage) {
  const ScratchDir dir("trunc");
  const auto file = dir / "t.mcap";
  const auto cut_file = dir / "cut.mcap";
  const Recording r = make_recording(600, 3, /*jitter=*/false);
  WriterOptions options;
  options.compression = GetParam();
  options.chunk_size = 4 * 1024;
  write_recording(file, r, options);
  const auto bytes = read_file(file);
  const Reader intact(file);
  // Messages per chunk, in file order (no jitter: file order is time order).
  std::vector<std::pair<std::uint64_t, std::size_t>> chunk_ends;  // (end offset, messages so far)
  std::size_t so_far = 0;
  for (const ChunkIndex& ci : intact.chunk_indexes()) {
    for (const Message& m : r.messages) {
      if (m.log_time >= ci.message_start_time && m.log_time <= ci.message_end_time) ++so_far;
    }
    chunk_ends.emplace_back(ci.chunk_start_offset + ci.chunk_length, so_far);
  }
  ASSERT_EQ(so_far, r.messages.size());
  const auto ends =
      GetParam() == Compression::kNone ? message_ends(bytes, r) : std::vector<std::uint64_t>{};

  std::size_t cuts = 0;
  for (std::size_t cut = 0; cut < bytes.size(); cut += (cut < 64 ? 1 : 97)) {
    ++cuts;
    write_file(cut_file, bytes.data(), cut);
    std::size_t in_complete_chunks = 0;
    std::optional<std::uint64_t> cut_chunk;  // the chunk the cut is in, past its record header
    for (std::size_t k = 0; k < chunk_ends.size(); ++k) {
      const ChunkIndex& ci = intact.chunk_indexes()[k];
      if (chunk_ends[k].first <= cut) in_complete_chunks = chunk_ends[k].second;
      if (cut >= ci.chunk_start_offset + 9 && cut < chunk_ends[k].first) {
        cut_chunk = ci.chunk_start_offset;
      }
    }
    if (cut < 8) {  // not even the magic: not MCAP
      try {
        Reader reader(cut_file);
        FAIL() << "a file cut at " << cut << " opened";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("cut.mcap"), std::string::npos) << e.what();
        EXPECT_EQ(e.offset(), 0u) << e.what();
      }
    } else {
      // Scanned: the messages of every whole chunk, the cut chunk skipped and reported.
      Reader reader(cut_file);
      EXPECT_FALSE(reader.indexed()) << cut;
      EXPECT_NE(reader.notice().find("cut.mcap: offset "), std::string::npos) << reader.notice();
      EXPECT_NE(reader.notice().find("scanned"), std::string::npos) << reader.notice();
      const std::vector<Message> read = reader.read_messages();
      ASSERT_EQ(read.size(), in_complete_chunks) << "cut at " << cut << ": " << reader.notice();
      for (std::size_t i = 0; i < read.size(); ++i) ASSERT_TRUE(same(read[i], r.messages[i])) << i;
      EXPECT_EQ(reader.statistics().message_count, in_complete_chunks);
      if (cut_chunk) {
        ASSERT_EQ(reader.damage().size(), 1u) << "cut at " << cut << ": " << reader.notice();
        EXPECT_EQ(reader.damage()[0].offset, *cut_chunk);
        EXPECT_NE(reader.damage()[0].what.find("runs past the end of the file"), std::string::npos)
            << reader.damage()[0].what;
      } else {
        EXPECT_TRUE(reader.damage().empty())
            << "cut at " << cut << ": " << reader.describe(reader.damage().front());
      }
    }
    std::vector<Message> got;
    const RecoverResult rec = recover(cut_file, [&](const Message& m) { got.push_back(m); });
    ASSERT_FALSE(rec.complete) << cut;
    ASSERT_TRUE(rec.damage_offset.has_value());
    EXPECT_LE(*rec.damage_offset, cut);
    EXPECT_NE(rec.error.find("cut.mcap: offset " + std::to_string(*rec.damage_offset)),
              std::string::npos)
        << rec.error;
    ASSERT_LE(got.size(), r.messages.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(same(got[i], r.messages[i])) << i;
    ASSERT_EQ(rec.statistics.message_count, got.size());
    if (GetParam() == Compression::kNone) {
      // Exactly the messages whose records end before the cut.
      const auto complete = static_cast<std::size_t>(
          std::count_if(ends.begin(), ends.end(), [&](std::uint64_t e) { return e <= cut; }));
      ASSERT_EQ(got.size(), complete) << "cut at " << cut << ": " << rec.error;
    } else {
      // Every message of every complete chunk, plus what decodes of the cut one.
      ASSERT_GE(got.size(), in_complete_chunks) << "cut at " << cut << ": " << rec.error;
    }
  }
  EXPECT_GT(cuts, 100u);
}

TEST_P(McapCompression, CorruptChunkIsNamed) {
  const ScratchDir dir("crc");
  const auto file = dir / "c.mcap";
  const auto bad = dir / "bad.mcap";
  const Recording r = make_recording(500, 3, /*jitter=*/false);
  WriterOptions options;
  options.compression = GetParam();
  options.chunk_size = 4 * 1024;
  write_recording(file, r, options);
  const Reader intact(file);
  ASSERT_GE(intact.chunk_indexes().size(), 4u);
  const ChunkIndex& victim = intact.chunk_indexes()[2];
  auto bytes = read_file(file);
  bytes[victim.chunk_start_offset + victim.chunk_length - 20] ^= 0x5A;
  write_file(bad, bytes.data(), bytes.size());

  Reader reader(bad);  // the summary is intact
  EXPECT_TRUE(reader.indexed());
  EXPECT_TRUE(reader.notice().empty()) << reader.notice();
  // Reading only the chunks before the damage does not come to it.
  ReadOptions early;
  early.end = intact.chunk_indexes()[1].message_end_time;
  EXPECT_FALSE(reader.read_messages(early).empty());
  EXPECT_TRUE(reader.damage().empty());
  // Reading all of it skips the damaged chunk, names it and goes on with the next.
  const std::vector<Message> all = reader.read_messages();
  ASSERT_EQ(reader.damage().size(), 1u);
  EXPECT_EQ(reader.damage()[0].offset, victim.chunk_start_offset);
  const std::string what = reader.describe(reader.damage()[0]);
  EXPECT_NE(what.find("bad.mcap: offset " + std::to_string(victim.chunk_start_offset) + ": Chunk"),
            std::string::npos)
      << what;
  if (GetParam() == Compression::kNone) {
    EXPECT_NE(what.find("CRC mismatch"), std::string::npos) << what;
  }
  std::vector<Message> others;
  for (const Message& m : r.messages) {
    if (m.log_time < victim.message_start_time || m.log_time > victim.message_end_time) {
      others.push_back(m);
    }
  }
  ASSERT_EQ(all.size(), others.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_TRUE(same(all[i], others[i])) << i;
  reader.read_messages();
  EXPECT_EQ(reader.damage().size(), 1u);  // each damaged chunk once

  std::vector<Message> got;
  const RecoverResult rec = recover(bad, [&](const Message& m) { got.push_back(m); });
  EXPECT_FALSE(rec.complete);
  EXPECT_EQ(rec.damage_offset, victim.chunk_start_offset) << rec.error;
  std::size_t before = 0;
  for (const Message& m : r.messages) {
    if (m.log_time < victim.message_start_time) ++before;
  }
  EXPECT_EQ(got.size(), before) << rec.error;
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(same(got[i], r.messages[i]));
}

TEST(McapReader, CorruptSummaryIsScannedAndRecoverKeepsEveryMessage) {
  const ScratchDir dir("summary");
  const Recording r = make_recording(300, 3, /*jitter=*/false);
  write_recording(dir / "s.mcap", r, {});
  auto bytes = read_file(dir / "s.mcap");
  // The footer's summary_start, then a byte inside the summary (a channel's topic).
  std::uint64_t summary_start = 0;
  const std::size_t footer = bytes.size() - 8 - 29;
  for (int i = 0; i < 8; ++i) {
    summary_start |= std::uint64_t{bytes[footer + 9 + static_cast<std::size_t>(i)]} << (8 * i);
  }
  const std::string topic = r.channels[1].topic;
  const auto at = std::search(bytes.begin() + static_cast<std::ptrdiff_t>(summary_start),
                              bytes.end(), topic.begin(), topic.end());
  ASSERT_NE(at, bytes.end());
  *(at + 3) ^= 0x20;
  write_file(dir / "bad.mcap", bytes.data(), bytes.size());
  {
    // Not trusted: the data section is scanned, every message intact and read.
    Reader reader(dir / "bad.mcap");
    EXPECT_FALSE(reader.indexed());
    EXPECT_NE(reader.notice().find("bad.mcap: offset " + std::to_string(summary_start) +
                                   ": summary section CRC mismatch"),
              std::string::npos)
        << reader.notice();
    const std::vector<Message> got = reader.read_messages();
    ASSERT_EQ(got.size(), r.messages.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(same(got[i], r.messages[i])) << i;
    EXPECT_TRUE(reader.damage().empty());
    EXPECT_EQ(reader.channels().at(2).topic, topic);
  }
  std::size_t n = 0;
  const RecoverResult rec = recover(dir / "bad.mcap", [&](const Message&) { ++n; });
  EXPECT_EQ(n, r.messages.size());
  EXPECT_FALSE(rec.complete);
  EXPECT_EQ(rec.damage_offset, summary_start) << rec.error;
  EXPECT_EQ(rec.channels.at(2).topic, topic);  // from the data section, intact
}

TEST(McapReader, FlippedBytesNeverCrash) {
  const ScratchDir dir("fuzz");
  const auto file = dir / "f.mcap";
  const auto bad = dir / "flipped.mcap";
  for (const Compression c : {Compression::kZstd, Compression::kLz4, Compression::kNone}) {
    const Recording r = make_recording(200, 3, /*jitter=*/true);
    WriterOptions options;
    options.compression = c;
    options.chunk_size = 2 * 1024;
    write_recording(file, r, options);
    const auto bytes = read_file(file);
    std::mt19937 rng(static_cast<std::uint32_t>(c) + 11);
    std::uniform_int_distribution<std::size_t> where(0, bytes.size() - 1);
    std::uniform_int_distribution<int> mask(1, 255);
    std::size_t detected = 0;
    for (int trial = 0; trial < 400; ++trial) {
      auto copy = bytes;
      const auto n_flips = static_cast<std::size_t>(trial % 3 + 1);
      for (std::size_t k = 0; k < n_flips; ++k) {
        copy[where(rng)] ^= static_cast<std::uint8_t>(mask(rng));
      }
      write_file(bad, copy.data(), copy.size());
      bool failed = false;
      try {
        // Damage is skipped, never thrown; what is read is what was written (chunk CRCs).
        Reader reader(bad);
        for (const Message& m : reader.read_messages()) {
          ASSERT_LT(m.sequence, r.messages.size());
          EXPECT_TRUE(same(m, r.messages[m.sequence])) << m.sequence;
        }
        failed = !reader.notice().empty() || !reader.damage().empty();
      } catch (const Error& e) {
        failed = true;
        EXPECT_NE(std::string(e.what()).find("flipped.mcap"), std::string::npos) << e.what();
        EXPECT_EQ(e.offset(), 0u) << e.what();  // only "not MCAP" (the magic) throws
      }
      RecoverResult rec;
      EXPECT_NO_THROW(rec = recover(bad));
      if (failed || !rec.complete) ++detected;
      if (!rec.complete) {
        EXPECT_NE(rec.error.find("flipped.mcap: offset"), std::string::npos) << rec.error;
      }
    }
    // Chunk, data and summary CRCs catch nearly every flip.
    EXPECT_GT(detected, 380u) << compression_name(c);
  }
}

}  // namespace
}  // namespace sensornet::mcap

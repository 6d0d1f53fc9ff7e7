// Recordings without their ending (issue 17): RecordingReader counts what it scanned and
// skipped, and `sensornet-replay` and `fusion_server --input` read a recording cut in the
// middle of a chunk (a recorder killed by SIGKILL) or with a damaged chunk: one warning per
// file with the notice and the counts, every whole chunk's messages, exit 0.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../mcap/mcap_test_util.hpp"
#include "sensornet/dds/topics.hpp"
#include "sensornet/recording/recording_reader.hpp"
#include "sensornet/recording/recording_writer.hpp"
#include "sensornet/testing/fixtures.hpp"
#include "sensornet/testing/test_domain.hpp"

namespace sensornet {
namespace {

namespace fs = std::filesystem;
using mcap::test::ScratchDir;

constexpr int kMessages = 400;
constexpr uint64_t kT0 = 1'000'000'000ULL;
constexpr uint64_t kStep = 10'000'000ULL;  // 10 ms

using mcap::test::CliRun;
using mcap::test::has;
using mcap::test::run_command;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// A status recording of small chunks, and where its chunks are.
class DamagedRecording : public ::testing::Test {
 protected:
  void SetUp() override {
    mcap::WriterOptions options;
    options.chunk_size = 2048;
    recording::RecordingWriter w(file_, options);
    for (int i = 0; i < kMessages; ++i) {
      auto s = testing::make_fixture<NodeStatus>("node");
      s.header.stamp =
          Time::from_nanoseconds(static_cast<int64_t>(kT0 + kStep * static_cast<uint64_t>(i)));
      w.write(topics::kStatus.name, s, kT0 + kStep * static_cast<uint64_t>(i));
    }
    w.close();
    bytes_ = mcap::test::read_file(file_);
    chunks_ = mcap::Reader(file_).chunk_indexes();
    ASSERT_GE(chunks_.size(), 6u);
  }
  // Messages of the chunks before chunks_[k] (log times rise: a chunk holds one range).
  std::size_t before(std::size_t k) const {
    return static_cast<std::size_t>((chunks_[k].message_start_time - kT0) / kStep);
  }
  // The recording cut in the middle of chunks_[k], as `name`.
  fs::path cut_in_chunk(std::size_t k, const std::string& name) const {
    const uint64_t at = chunks_[k].chunk_start_offset + chunks_[k].chunk_length / 2;
    mcap::test::write_file(dir_ / name, bytes_.data(), at);
    return dir_ / name;
  }
  // The recording with a byte flipped near the end of chunks_[k], as `name`.
  fs::path flip_in_chunk(std::size_t k, const std::string& name) const {
    auto bytes = bytes_;
    bytes[chunks_[k].chunk_start_offset + chunks_[k].chunk_length - 10] ^= 0x5A;
    mcap::test::write_file(dir_ / name, bytes.data(), bytes.size());
    return dir_ / name;
  }

  ScratchDir dir_{"rec"};
  fs::path file_ = dir_ / "rec.mcap";
  std::vector<uint8_t> bytes_;
  std::vector<mcap::ChunkIndex> chunks_;
};

TEST_F(DamagedRecording, PlaybackCountsScannedFilesAndSkippedChunks) {
  const std::size_t k = chunks_.size() / 2;
  const fs::path cut = cut_in_chunk(k, "cut.mcap");
  const mcap::ChunkIndex& c = chunks_[2];
  recording::RecordingReader reader({cut, flip_in_chunk(2, "flip.mcap")});
  std::size_t n = 0;
  const auto stats = reader.play({}, [&](const recording::RecordedMessage&) {
    ++n;
    return true;
  });
  const std::size_t in_c = before(3) - before(2);
  EXPECT_EQ(n, before(k) + kMessages - in_c);
  EXPECT_EQ(stats.messages, n);
  EXPECT_EQ(stats.scanned_files, 1u);
  EXPECT_EQ(stats.damaged_chunks, 2u);
  ASSERT_EQ(stats.damaged.size(), 2u);
  EXPECT_EQ(stats.damaged[0].file, cut.string());
  EXPECT_EQ(stats.damaged[0].messages, before(k));
  ASSERT_EQ(stats.damaged[0].chunks.size(), 1u);
  EXPECT_EQ(stats.damaged[0].chunks[0].offset, chunks_[k].chunk_start_offset);
  EXPECT_TRUE(stats.damaged[1].notice.empty()) << stats.damaged[1].notice;
  EXPECT_EQ(stats.damaged[1].messages, static_cast<uint64_t>(kMessages) - in_c);
  ASSERT_EQ(stats.damaged[1].chunks.size(), 1u);
  EXPECT_EQ(stats.damaged[1].chunks[0].offset, c.chunk_start_offset);

  const auto lines = recording::damage_warnings(stats);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_TRUE(has(lines[0],
                  cut.string() + ": offset " +
                      std::to_string(chunks_[k].chunk_start_offset + chunks_[k].chunk_length / 2) +
                      ": no footer"))
      << lines[0];
  EXPECT_TRUE(has(lines[0], "; scanned")) << lines[0];
  EXPECT_TRUE(has(lines[0], "; 1 damaged chunk skipped (offset " +
                                std::to_string(chunks_[k].chunk_start_offset) + ": "))
      << lines[0];
  EXPECT_TRUE(has(lines[0], "; " + std::to_string(before(k)) + " messages read")) << lines[0];
  EXPECT_TRUE(has(lines[1], (dir_ / "flip.mcap").string() + ": 1 damaged chunk skipped (offset " +
                                std::to_string(c.chunk_start_offset) + ": Chunk"))
      << lines[1];
}

TEST_F(DamagedRecording, ReplayReadsATruncatedRecording) {
  const std::size_t k = chunks_.size() / 2;
  const fs::path cut = cut_in_chunk(k, "cut.mcap");
  const testing::DomainLease domain;
  const CliRun r = run_command(std::string("'") + SENSORNET_REPLAY + "' " + quoted(cut) +
                               " --max --max-rate 0 --linger 0 --quiet --loopback --domain " +
                               std::to_string(domain.id()));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string n = std::to_string(before(k));
  EXPECT_TRUE(has(r.output, "replayed " + n + " messages")) << r.output;
  EXPECT_TRUE(has(r.output, cut.string() + ": offset ")) << r.output;
  EXPECT_TRUE(has(r.output, "no footer")) << r.output;
  EXPECT_TRUE(has(r.output, "; 1 damaged chunk skipped (offset " +
                                std::to_string(chunks_[k].chunk_start_offset)))
      << r.output;
  EXPECT_TRUE(has(r.output, "; " + n + " messages read")) << r.output;
  EXPECT_TRUE(has(r.output, "1 file(s) scanned, 1 damaged chunk(s) skipped")) << r.output;
}

TEST_F(DamagedRecording, FusionServerInputReadsATruncatedRecordingAndADamagedChunk) {
  const std::size_t k = chunks_.size() / 2;
  const fs::path cut = cut_in_chunk(k, "cut.mcap");
  for (const fs::path& input : {cut, flip_in_chunk(1, "flip.mcap")}) {
    SCOPED_TRACE(input.filename().string());
    const bool is_cut = input == cut;
    const std::size_t n = is_cut ? before(k) : kMessages - (before(2) - before(1));
    const CliRun r = run_command(std::string("'") + SENSORNET_FUSION_SERVER + "' --input " +
                                 quoted(input) + " --out " + quoted(dir_ / "out") + " --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(
        has(r.output, input.string() + (is_cut ? ": offset " : ": 1 damaged chunk skipped")))
        << r.output;
    EXPECT_EQ(has(r.output, "no footer"), is_cut) << r.output;
    EXPECT_TRUE(has(r.output, "1 damaged chunk skipped (offset " +
                                  std::to_string(chunks_[is_cut ? k : 1].chunk_start_offset)))
        << r.output;
    EXPECT_TRUE(has(r.output, "; " + std::to_string(n) + " messages read")) << r.output;
    EXPECT_TRUE(has(r.output, std::to_string(n) + " messages (0 undecodable")) << r.output;
  }
}

}  // namespace
}  // namespace sensornet

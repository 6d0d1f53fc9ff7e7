// sensornet-info on intact, truncated and corrupt files: what it prints and its exit codes.

#include <gtest/gtest.h>

#include <string>

#include "mcap_test_util.hpp"

namespace sensornet::mcap {
namespace {

using test::CliRun;
using test::has;

CliRun info(const std::string& args) {
  return test::run_command(std::string("'") + SENSORNET_INFO_BINARY + "' " + args);
}

TEST(McapInfoCli, IntactTruncatedAndRecovered) {
  const test::ScratchDir dir("cli");
  const auto file = dir / "rec.mcap";
  const test::Recording r = test::make_recording(900, 3, /*jitter=*/false);
  WriterOptions options;
  options.chunk_size = 4 * 1024;
  test::write_recording(file, r, options);

  const CliRun ok = info("'" + file.string() + "'");
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_TRUE(has(ok.output, "messages:    900")) << ok.output;
  EXPECT_TRUE(has(ok.output, "zstd")) << ok.output;
  EXPECT_TRUE(has(ok.output, "duration:    8.990 s")) << ok.output;  // 900 messages, 10 ms apart
  for (const Channel& c : r.channels) {
    EXPECT_TRUE(has(ok.output, c.topic)) << ok.output;
    EXPECT_TRUE(has(ok.output, "reliability: ")) << ok.output;
  }
  for (const Schema& s : r.schemas) EXPECT_TRUE(has(ok.output, s.name)) << ok.output;
  EXPECT_TRUE(has(ok.output, "300 msgs")) << ok.output;

  const CliRun intact = info("--recover '" + file.string() + "'");
  EXPECT_EQ(intact.status, 0) << intact.output;
  EXPECT_TRUE(has(intact.output, "damage:      none")) << intact.output;

  const auto bytes = test::read_file(file);
  const auto cut = dir / "cut.mcap";
  test::write_file(cut, bytes.data(), bytes.size() / 2);
  const CliRun damaged = info("'" + cut.string() + "'");
  EXPECT_EQ(damaged.status, 2) << damaged.output;
  EXPECT_TRUE(has(damaged.output, "cut.mcap: offset ")) << damaged.output;
  EXPECT_TRUE(has(damaged.output, "--recover")) << damaged.output;
  // Read by a scan (issue 17), which it says, and still damaged with --quick.
  EXPECT_TRUE(has(damaged.output, "notice:      " + cut.string() + ": offset " +
                                      std::to_string(bytes.size() / 2) + ": no footer"))
      << damaged.output;
  EXPECT_TRUE(
      has(damaged.output, "source:      linear scan (footer or summary missing or damaged)"))
      << damaged.output;
  const CliRun quick = info("--quick '" + cut.string() + "'");
  EXPECT_EQ(quick.status, 2) << quick.output;
  EXPECT_TRUE(has(quick.output, "; scanned")) << quick.output;

  const CliRun recovered = info("--recover '" + cut.string() + "'");
  EXPECT_EQ(recovered.status, 2) << recovered.output;
  EXPECT_TRUE(has(recovered.output, "damage:      " + cut.string() + ": offset "))
      << recovered.output;
  EXPECT_TRUE(has(recovered.output, "truncated")) << recovered.output;
  std::size_t n = 0;
  recover(cut, [&](const Message&) { ++n; });
  EXPECT_GT(n, 300u);
  EXPECT_TRUE(has(recovered.output, "recovered:   " + std::to_string(n) + " complete messages"))
      << recovered.output;

  const CliRun missing = info("'" + (dir / "missing.mcap").string() + "'");
  EXPECT_EQ(missing.status, 2) << missing.output;
  EXPECT_TRUE(has(missing.output, "missing.mcap: cannot open")) << missing.output;
}

// A chunk damaged in the middle of a file whose summary is whole (issue 17: it was called
// intact, exit 0): the summary alone cannot tell, the read-through does.
TEST(McapInfoCli, AChunkDamagedInTheMiddleIsFoundBehindAWholeSummary) {
  const test::ScratchDir dir("cli_chunk");
  const auto file = dir / "rec.mcap";
  const test::Recording r = test::make_recording(900, 3, /*jitter=*/false);
  WriterOptions options;
  options.chunk_size = 4 * 1024;
  test::write_recording(file, r, options);
  auto bytes = test::read_file(file);
  const std::size_t at = bytes.size() / 3;  // inside the data section, among the chunks
  bytes[at] = static_cast<decltype(bytes)::value_type>(bytes[at] ^ 0x5a);
  const auto bad = dir / "bad.mcap";
  test::write_file(bad, bytes.data(), bytes.size());

  const CliRun quick = info("--quick '" + bad.string() + "'");
  EXPECT_EQ(quick.status, 0) << quick.output;  // the summary is intact and says 900
  EXPECT_TRUE(has(quick.output, "messages:    900")) << quick.output;

  const CliRun full = info("'" + bad.string() + "'");
  EXPECT_EQ(full.status, 2) << full.output;
  EXPECT_TRUE(has(full.output, "damage:      " + bad.string() + ": offset ")) << full.output;
  EXPECT_TRUE(has(full.output, "complete messages before the damage")) << full.output;
  EXPECT_FALSE(has(full.output, "verified:")) << full.output;

  const CliRun intact = info("'" + file.string() + "'");
  EXPECT_EQ(intact.status, 0) << intact.output;
  EXPECT_TRUE(has(intact.output,
                  "verified:    every record, chunk CRC and the data CRC (900 "
                  "messages)"))
      << intact.output;
}

}  // namespace
}  // namespace sensornet::mcap

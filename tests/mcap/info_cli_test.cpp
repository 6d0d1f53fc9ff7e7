// sensornet-info on intact, truncated and corrupt files: what it prints and its exit codes.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "mcap_test_util.hpp"

namespace sensornet::mcap {
namespace {

struct CliRun {
  int status = -1;
  std::string out;  // stdout and stderr
};

CliRun info(const std::string& args) {
  const std::string command = std::string("'") + SENSORNET_INFO_BINARY + "' " + args + " 2>&1";
  CliRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(McapInfoCli, IntactTruncatedAndRecovered) {
  const test::ScratchDir dir("cli");
  const auto file = dir / "rec.mcap";
  const test::Recording r = test::make_recording(900, 3, /*jitter=*/false);
  WriterOptions options;
  options.chunk_size = 4 * 1024;
  test::write_recording(file, r, options);

  const CliRun ok = info("'" + file.string() + "'");
  EXPECT_EQ(ok.status, 0) << ok.out;
  EXPECT_TRUE(has(ok.out, "messages:    900")) << ok.out;
  EXPECT_TRUE(has(ok.out, "zstd")) << ok.out;
  EXPECT_TRUE(has(ok.out, "duration:    8.990 s")) << ok.out;  // 900 messages, 10 ms apart
  for (const Channel& c : r.channels) {
    EXPECT_TRUE(has(ok.out, c.topic)) << ok.out;
    EXPECT_TRUE(has(ok.out, "reliability: ")) << ok.out;
  }
  for (const Schema& s : r.schemas) EXPECT_TRUE(has(ok.out, s.name)) << ok.out;
  EXPECT_TRUE(has(ok.out, "300 msgs")) << ok.out;

  const CliRun intact = info("--recover '" + file.string() + "'");
  EXPECT_EQ(intact.status, 0) << intact.out;
  EXPECT_TRUE(has(intact.out, "damage:      none")) << intact.out;

  const auto bytes = test::read_file(file);
  const auto cut = dir / "cut.mcap";
  test::write_file(cut, bytes.data(), bytes.size() / 2);
  const CliRun damaged = info("'" + cut.string() + "'");
  EXPECT_EQ(damaged.status, 2) << damaged.out;
  EXPECT_TRUE(has(damaged.out, "cut.mcap: offset ")) << damaged.out;
  EXPECT_TRUE(has(damaged.out, "--recover")) << damaged.out;

  const CliRun recovered = info("--recover '" + cut.string() + "'");
  EXPECT_EQ(recovered.status, 2) << recovered.out;
  EXPECT_TRUE(has(recovered.out, "damage:      " + cut.string() + ": offset ")) << recovered.out;
  EXPECT_TRUE(has(recovered.out, "truncated")) << recovered.out;
  std::size_t n = 0;
  recover(cut, [&](const Message&) { ++n; });
  EXPECT_GT(n, 300u);
  EXPECT_TRUE(has(recovered.out, "recovered:   " + std::to_string(n) + " complete messages"))
      << recovered.out;

  const CliRun missing = info("'" + (dir / "missing.mcap").string() + "'");
  EXPECT_EQ(missing.status, 2) << missing.out;
  EXPECT_TRUE(has(missing.out, "missing.mcap: cannot open")) << missing.out;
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
  EXPECT_EQ(quick.status, 0) << quick.out;  // the summary is intact and says 900
  EXPECT_TRUE(has(quick.out, "messages:    900")) << quick.out;

  const CliRun full = info("'" + bad.string() + "'");
  EXPECT_EQ(full.status, 2) << full.out;
  EXPECT_TRUE(has(full.out, "damage:      " + bad.string() + ": offset ")) << full.out;
  EXPECT_TRUE(has(full.out, "complete messages before the damage")) << full.out;
  EXPECT_FALSE(has(full.out, "verified:")) << full.out;

  const CliRun intact = info("'" + file.string() + "'");
  EXPECT_EQ(intact.status, 0) << intact.out;
  EXPECT_TRUE(has(intact.out,
                  "verified:    every record, chunk CRC and the data CRC (900 "
                  "messages)"))
      << intact.out;
}

}  // namespace
}  // namespace sensornet::mcap

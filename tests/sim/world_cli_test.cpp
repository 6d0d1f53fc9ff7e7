// sensornet-world stops on SIGINT/SIGTERM while it maps a log, within the scan it is at, and
// writes nothing: the world files of an earlier run stay as they were. Stopped at a point of
// its own progress output (interrupted_run.hpp), not by timing.

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

#include "interrupted_run.hpp"
#include "sensornet/testing/child_process.hpp"

namespace sensornet {
namespace {

namespace fs = std::filesystem;

class WorldCli : public ::testing::TestWithParam<int> {};

TEST_P(WorldCli, ASignalStopsTheMappingAndLeavesTheOldWorldAsItWas) {
  const int sig = GetParam();
  const fs::path dir = fs::path(SENSORNET_SCRATCH_DIR) / ("world-" + std::to_string(sig));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The world of an earlier run: the loop of rooms, written by the same tool.
  ASSERT_EQ(testing::ChildProcess({SENSORNET_WORLD_BIN, "--rooms-loop", "--out", dir.string()},
                                  {.stderr_to_stdout = true})
                .wait(),
            0);
  const auto before = fs::file_size(dir / "world.pgm");
  const auto written = fs::last_write_time(dir / "world.pgm");

  const testing::InterruptedRun r = testing::interrupt_at(
      {SENSORNET_WORLD_BIN, "--carmen", SENSORNET_LOG, "--out", dir.string()}, "mapping  1", sig);
  ASSERT_TRUE(r.reached) << r.output;
  EXPECT_EQ(r.exit_code, 128 + sig) << r.output;
  EXPECT_NE(r.output.find("nothing written"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("mapping 100.0 %"), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(dir / "world.pgm"), before);
  EXPECT_EQ(fs::last_write_time(dir / "world.pgm"), written);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"world.pgm", "world.png", "world.yaml"}));
}

INSTANTIATE_TEST_SUITE_P(Signals, WorldCli, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& p) { return p.param == SIGINT ? "SIGINT" : "SIGTERM"; });

}  // namespace
}  // namespace sensornet

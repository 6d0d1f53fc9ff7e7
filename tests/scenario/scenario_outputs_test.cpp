// sensornet-scenario stopped by SIGINT in the middle of the rooms loop (issue 17): exit code
// 130, and what it writes then is complete: the contract files of the simulated time so far
// (summary.json saying so), the --record file closed and readable, no temporaries. Held at
// a progress line by its own output (interrupted_run.hpp), not by timing: the one after the
// robot's first SLAM step (so there is a robot map to make a global map of); the progress
// lines after it add up to 7 kB, the pipe holds 4 kB.

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "interrupted_run.hpp"
#include "offline_files.hpp"
#include "sensornet/io/atomic_file.hpp"
#include "sensornet/mapping/map_io.hpp"
#include "sensornet/recording/recording_reader.hpp"

namespace sensornet {
namespace {

namespace fs = std::filesystem;

TEST(ScenarioOutputs, SigintStopsARunWhichWritesWhatItHasAndExits130) {
  const fs::path dir = fs::path(SENSORNET_SCRATCH_DIR) / "sigint";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const testing::InterruptedRun r = testing::interrupt_at(
      {SENSORNET_SCENARIO_BIN, std::string(SENSORNET_SCENARIO_DIR) + "/rooms-loop.yaml", "--out",
       (dir / "out").string(), "--record", (dir / "rooms.mcap").string(), "--log-level", "info"},
      " 1 SLAM steps,", SIGINT);
  ASSERT_TRUE(r.reached) << r.output;
  EXPECT_EQ(r.exit_code, 130) << r.output;
  EXPECT_NE(r.output.find("interrupted by SIGINT: wrote the outputs of the first"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(testing::files_under(dir),
            (std::vector<std::string>{"out/global.pgm", "out/global.png", "out/global.yaml",
                                      "out/registrations.jsonl", "out/robot_map.pgm",
                                      "out/robot_map.png", "out/robot_map.yaml", "out/sensors.csv",
                                      "out/summary.json", "out/trajectory.txt", "rooms.mcap"}));
  for (const std::string& f : testing::files_under(dir)) {
    EXPECT_FALSE(io::is_temporary(fs::path(f).filename().string())) << f;
  }
  const auto summary = nlohmann::json::parse(testing::read_bytes(dir / "out" / "summary.json"));
  EXPECT_EQ(summary.value("interrupted", false), true);
  // Stopped before the loop's end (61.45 s).
  EXPECT_LT(summary["timings"]["simulated_s"].get<double>(), 61.0);
  EXPECT_GT(mapping::load_map(dir / "out" / "global.yaml").width, 0U);
  // The recording was finished (summary, footer), not cut off.
  recording::RecordingReader reader({dir / "rooms.mcap"});
  std::size_t messages = 0;
  reader.play({}, [&](const recording::RecordedMessage&) {
    ++messages;
    return true;
  });
  EXPECT_GT(messages, 0U);
}

}  // namespace
}  // namespace sensornet

// fusion_server over recordings stopped by SIGTERM mid-run (issue 17): exit code 143, and
// what it writes then is complete: the global map, estimates.csv, the state and fusion.mcap
// of the messages so far, no temporaries. The input is made here (the rooms loop recorded
// with sensornet-scenario --record, robot_node --input over it), so this test needs none of
// the offline fixtures. Held at a progress line by its own output (interrupted_run.hpp),
// not by timing: the first progress line with a sensor locked (so there is a global map);
// the run's progress and log lines after it add up to 7 kB, the pipe holds 4 kB.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <filesystem>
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

TEST(FusionServerOutputs, SigtermStopsARunWhichWritesWhatItHasAndExits143) {
  const fs::path dir = fs::path(SENSORNET_SCRATCH_DIR) / "sigterm";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto rec =
      testing::run("'" + std::string(SENSORNET_SCENARIO_BIN) + "' '" + SENSORNET_SCENARIO_DIR +
                       "/rooms-loop.yaml' --quiet --out '" + (dir / "scenario").string() +
                       "' --record '" + (dir / "rooms.mcap").string() + "'",
                   dir / "scenario.txt");
  ASSERT_EQ(rec.exit_code, 0) << rec.stderr_text;
  const auto robot = testing::run("'" + std::string(SENSORNET_ROBOT_NODE) + "' --input '" +
                                      (dir / "rooms.mcap").string() + "' --out '" +
                                      (dir / "robot").string() + "' --quiet --log-level warn",
                                  dir / "robot.txt");
  ASSERT_EQ(robot.exit_code, 0) << robot.stderr_text;

  const fs::path out = dir / "fusion";
  const testing::InterruptedRun r = testing::interrupt_at(
      {SENSORNET_FUSION_SERVER, "--input", (dir / "rooms.mcap").string(), "--input",
       (dir / "robot" / "robot.mcap").string(), "--out", out.string(), "--log-level", "info"},
      "1/4 sensors locked", SIGTERM);
  ASSERT_TRUE(r.reached) << r.output;
  EXPECT_EQ(r.exit_code, 143) << r.output;
  EXPECT_NE(r.output.find("interrupted by SIGTERM: wrote the outputs of the first"),
            std::string::npos)
      << r.output;
  const std::vector<std::string> files = testing::files_under(out);
  for (const char* f : {"estimates.csv", "fusion.mcap", "global.pgm", "global.png", "global.yaml",
                        "state/state.yaml"}) {
    EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f;
  }
  for (const std::string& f : files) {
    EXPECT_FALSE(io::is_temporary(fs::path(f).filename().string())) << f;
  }
  EXPECT_EQ(testing::read_bytes(out / "estimates.csv")
                .rfind("sensor_id,state,x,y,theta,fit_score,overlap,reason\n", 0),
            0U);
  EXPECT_GT(mapping::load_map(out / "global.yaml").width, 0U);
  // Closed (summary, footer), and cut short: it ends before the input does.
  recording::RecordingReader fusion({out / "fusion.mcap"});
  recording::RecordingReader input({dir / "rooms.mcap"});
  EXPECT_LT(fusion.end_time_ns(), input.end_time_ns());
}

}  // namespace
}  // namespace sensornet

// robot_node's offline outputs when a run does not end well (issue 17): a final save that
// fails (a full disk, tests/support/full_disk.cpp preloaded) is exit code 1 with the file and
// the reason named, and leaves the previous run's files as they were, with no temporaries;
// SIGTERM and SIGINT stop a run over a long log between two scans, and what it writes then
// is complete: the path and the map of the scans so far, stats.json saying so, exit code
// 143 / 130.
//
// No timing: the run is held by its own output (interrupted_run.hpp). The test reads its
// stderr up to the first progress line and then stops reading; the pipe holds one page, so
// the run can get only a few hundred scans further (one progress line per 25 scans) before
// it waits, far from the end of the log, when the signal comes.

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "interrupted_run.hpp"
#include "offline_files.hpp"
#include "sensornet/io/atomic_file.hpp"
#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mapping/map_png.hpp"

namespace sensornet {
namespace {

namespace fs = std::filesystem;

const std::string kRobotNode = SENSORNET_ROBOT_NODE;
const fs::path kData = SENSORNET_DATA_DIR;
const fs::path kScratch = SENSORNET_SCRATCH_DIR;
const std::string kFullDisk = SENSORNET_FULL_DISK;
const fs::path kShortLog = kData / "carmen" / "orebro-noisy.log.gz";  // 237 scans, ~1 s
const fs::path kLongLog = kData / "benchmark" / "intel-raw.log.gz";   // 13 631 scans
constexpr std::size_t kLongLogScans = 13631;

fs::path scratch(const std::string& name) {
  const fs::path d = kScratch / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return fs::canonical(d);
}

std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& f : testing::files_under(dir)) files[f] = testing::read_bytes(dir / f);
  return files;
}

std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const std::string& f : testing::files_under(dir)) {
    if (io::is_temporary(fs::path(f).filename().string())) found.push_back(f);
  }
  return found;
}

std::string short_run(const fs::path& out) {
  // FastSLAM alone: five files, the trajectory written first (the back end adds graph.g2o).
  return "'" + kRobotNode + "' --carmen '" + kShortLog.string() + "' --out '" + out.string() +
         "' --backend off --particles 5 --quiet --log-level warn";
}

TEST(RobotNodeOutputs, AFailingFinalSaveExitsNonZeroNamingTheFileAndKeepsTheOldFiles) {
  const fs::path dir = scratch("full_disk");
  const fs::path out = dir / "out";
  const auto good = testing::run(short_run(out), dir / "good.txt");
  ASSERT_EQ(good.exit_code, 0) << good.stderr_text;
  const auto before = contents(out);
  ASSERT_EQ(before.size(), 5U);  // trajectory.txt, map.pgm/.yaml/.png, stats.json
  // Room for 1000 bytes: trajectory.txt (9.7 kB, the first file) cannot be written; room for
  // 100 kB: it can, and map.pgm (1.8 MB) cannot. Either way the run stops at that file.
  const std::map<std::size_t, std::string> first_failing = {{1000, "trajectory.txt"},
                                                            {100000, "map.pgm"}};
  for (const auto& [room, file] : first_failing) {
    const std::string env = "SENSORNET_FULL_DISK_DIR='" + out.string() +
                            "' SENSORNET_FULL_DISK_BYTES=" + std::to_string(room) +
                            " LD_PRELOAD='" + kFullDisk + "' ";
    const auto full = testing::run(env + short_run(out), dir / "full.txt");
    EXPECT_EQ(full.exit_code, 1) << full.stderr_text;
    const std::string reason = (out / file).string() + ": cannot write: No space left on device";
    EXPECT_NE(full.stderr_text.find(reason), std::string::npos) << full.stderr_text;
    EXPECT_EQ(temporaries(out), std::vector<std::string>{}) << room;
    // Every file whole: the one that failed and those after it as the last run left them,
    // those before it rewritten with the same bytes (the same log and seed).
    EXPECT_TRUE(contents(out) == before) << "room for " << room << " bytes";
  }
}

testing::InterruptedRun interrupt(const fs::path& out, int sig,
                                  const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {kRobotNode, "--carmen",    kLongLog.string(),
                                   "--out",    out.string(),  "--particles",
                                   "5",        "--log-level", "info"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  testing::InterruptedRun r = testing::interrupt_at(argv, "%  scans ", sig);
  EXPECT_TRUE(r.reached) << "no progress line: " << r.output;
  return r;
}

// The path of the scans placed, one "stamp x y theta" line each.
std::size_t check_trajectory(const fs::path& file) {
  std::istringstream in(testing::read_bytes(file));
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    double t = 0.0, x = 0.0, y = 0.0, theta = 0.0;
    std::string rest;
    EXPECT_TRUE(fields >> t >> x >> y >> theta) << file << ":" << n + 1 << ": " << line;
    EXPECT_FALSE(fields >> rest) << file << ":" << n + 1 << ": " << line;
    ++n;
  }
  return n;
}

void check_interrupted_outputs(const fs::path& out, const std::string& output) {
  EXPECT_EQ(temporaries(out), std::vector<std::string>{});
  const std::size_t poses = check_trajectory(out / "trajectory.txt");
  EXPECT_GT(poses, 0U);
  EXPECT_LT(poses, kLongLogScans);
  const auto stats = nlohmann::json::parse(testing::read_bytes(out / "stats.json"));
  EXPECT_EQ(stats.value("interrupted", false), true);
  EXPECT_EQ(stats["scans"], poses);
  EXPECT_EQ(stats["log_scans"], kLongLogScans);
  const OccupancyGrid map = mapping::load_map(out / "map.yaml");
  EXPECT_GT(map.width, 0U);
  const mapping::GreyImage png = mapping::opencv_image_codec().read(out / "map.png");
  EXPECT_GT(png.width, 0);
  const std::string said = "wrote the outputs of the first " + std::to_string(poses) + " of " +
                           std::to_string(kLongLogScans) + " scans";
  EXPECT_NE(output.find(said), std::string::npos) << output;
}

TEST(RobotNodeOutputs, SigtermStopsARunWhichWritesWhatItHasAndExits143) {
  const fs::path out = scratch("sigterm") / "out";
  const testing::InterruptedRun r = interrupt(out, SIGTERM, {"--backend", "off"});
  EXPECT_EQ(r.exit_code, 143) << r.output;
  EXPECT_NE(r.output.find("interrupted by SIGTERM"), std::string::npos) << r.output;
  EXPECT_EQ(testing::files_under(out), (std::vector<std::string>{"map.pgm", "map.png", "map.yaml",
                                                                 "stats.json", "trajectory.txt"}));
  check_interrupted_outputs(out, r.output);
}

TEST(RobotNodeOutputs, SigintStopsARunWithTheBackEndWhichWritesWhatItHasAndExits130) {
  // With the back end (the default): its final solve runs over the graph so far, and
  // graph.g2o is written.
  const fs::path out = scratch("sigint") / "out";
  const testing::InterruptedRun r = interrupt(out, SIGINT);
  EXPECT_EQ(r.exit_code, 130) << r.output;
  EXPECT_NE(r.output.find("interrupted by SIGINT"), std::string::npos) << r.output;
  EXPECT_EQ(testing::files_under(out),
            (std::vector<std::string>{"graph.g2o", "map.pgm", "map.png", "map.yaml", "stats.json",
                                      "trajectory.txt"}));
  check_interrupted_outputs(out, r.output);
  const std::string g2o = testing::read_bytes(out / "graph.g2o");
  EXPECT_NE(g2o.find("\nVERTEX_SE2 0 "), std::string::npos) << g2o.substr(0, 300);
  EXPECT_NE(g2o.find("\nFIX 0\n"), std::string::npos) << g2o.substr(0, 300);
  EXPECT_EQ(g2o.back(), '\n');
}

}  // namespace
}  // namespace sensornet

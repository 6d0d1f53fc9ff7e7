// sensornet-eval as a process: exit codes, report, JSON.

#include <sys/wait.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "eval_test_util.hpp"

namespace sensornet::eval {
namespace {

struct CliRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

CliRun run(const std::string& args) {
  const std::string command = std::string("'") + SENSORNET_EVAL_BINARY + "' " + args + " 2>&1";
  CliRun r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    r.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const char* kRef =
    "# t x y theta\n"
    "0.0 0 0 0\n0.1 1 0 0\n0.2 2 0 0\n0.3 3 0 0\n0.4 4 0 0\n0.5 5 0 0\n";

TEST(EvalCli, IdenticalFilesReportZeroAndWriteJson) {
  const testing::TempDir dir;
  const auto ref = dir.write("ref.txt", kRef);
  const auto json = dir.path() / "out.json";
  const CliRun r = run("traj '" + ref.string() + "' '" + ref.string() + "' --k 1,2,10 --json '" +
                       json.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("pairs        6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("by timestamp"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ATE          rmse 0.0000 m"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("RPE k=2"), std::string::npos) << r.output;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["association"]["method"], "timestamp");
  EXPECT_EQ(j["association"]["pairs"], 6);
  EXPECT_EQ(j["ate"]["rmse_m"], 0.0);
  ASSERT_EQ(j["rpe"].size(), 3U);
  EXPECT_EQ(j["rpe"][1]["k"], 2);
  EXPECT_EQ(j["rpe"][1]["pairs"], 4);
  EXPECT_EQ(j["rpe"][2]["pairs"], 0);
}

TEST(EvalCli, ByOrderFallbackPrintsNotice) {
  const testing::TempDir dir;
  const auto ref = dir.write("ref.txt", "0 0 0 0\n0 1 0 0\n0 2 0 0\n");
  const auto est = dir.write("est.txt", "0 0 0 0\n0 1 0.5 0\n");
  const CliRun r = run("traj '" + est.string() + "' '" + ref.string() + "' --json -");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("association fell back to scan order"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("shorter prefix"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"method\": \"order\""), std::string::npos) << r.output;
}

TEST(EvalCli, MalformedFileExitsTwoNamingFileAndLine) {
  const testing::TempDir dir;
  const auto ref = dir.write("ref.txt", kRef);
  const auto bad = dir.write("bad.txt", "0 0 0 0\n# fine\n0.1 1 zero 0\n");
  CliRun r = run("traj '" + bad.string() + "' '" + ref.string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string() + ":3: field 3 (y)"), std::string::npos) << r.output;

  const auto short_line = dir.write("short.txt", "0 0 0 0\n0.1 1\n");
  r = run("traj '" + ref.string() + "' '" + short_line.string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(short_line.string() + ":2: expected 4 fields"), std::string::npos)
      << r.output;

  r = run("traj '" + ref.string() + "' '" + (dir.path() / "absent.txt").string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("absent.txt: cannot open"), std::string::npos) << r.output;
}

TEST(EvalCli, BadUsageExitsTwo) {
  EXPECT_EQ(run("").status, 2);
  EXPECT_EQ(run("traj only-one-file").status, 2);
  EXPECT_EQ(run("traj a b --k 0").status, 2);
}

TEST(EvalCli, NoPairsExitsTwo) {
  const testing::TempDir dir;
  const auto ref = dir.write("ref.txt", kRef);
  const auto est = dir.write("est.txt", "10 0 0 0\n11 1 0 0\n");
  const CliRun r = run("traj '" + est.string() + "' '" + ref.string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no pose pairs"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sensornet::eval

// sensornet-eval as a process: exit codes, report, JSON.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "eval_test_util.hpp"
#include "sensornet/eval/relations.hpp"

namespace sensornet::eval {
namespace {

using sensornet::testing::CliRun;

CliRun run(const std::string& args) {
  return sensornet::testing::run_command(std::string("'") + SENSORNET_EVAL_BINARY + "' " + args);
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

// Poses at 0, 1, 2 s, given out of order; relations off by 1..4 m and 1..4 degrees, and one
// whose t2 has no pose within 0.1 s.
const char* kRelTraj = "0 0 0 0\n2 2 0 0\n1 1 0 0\n";
const char* kRelations =
    "# t1 t2 x y z roll pitch yaw\n"
    "0 1 2 0 0 0 0 0.017453292519943295\n"
    "1 2 3 0 0 0 0 0.034906585039886591\n"
    "0 2 5 0 0 0 0 0.052359877559829887\n"
    "2 0 -6 0 0 0 0 -0.069813170079773182\n"
    "0 1.5 1 0 0 0 0 0\n";

TEST(EvalCli, RelationsReportAndJsonHoldEveryFigure) {
  const testing::TempDir dir;
  const auto traj = dir.write("traj.txt", kRelTraj);
  const auto relations = dir.write("rel.relations", kRelations);
  const auto json = dir.path() / "out.json";
  const CliRun r = run("relations '" + traj.string() + "' '" + relations.string() + "' --json '" +
                       json.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("relations: 4 used, 1 skipped (tolerance 0.100 s)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(relations.string() + ":6: no trajectory pose within 0.100 s of t2"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(traj.string() + ":3: timestamp 1.000000 is earlier"), std::string::npos)
      << r.output;  // the notice about sorting
  // Errors 1, 2, 3, 4: mean 2.5, sample std sqrt(5/3); squares mean 7.5, std sqrt(43).
  EXPECT_NE(r.output.find("translational error  abs 2.5000 ± 1.2910 m    sq 7.500000 ± 6.557439 "
                          "m^2   min 1.0000  max 4.0000 m"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("rotational error     abs 2.500 ± 1.291 deg    sq 7.500 ± 6.557 "
                          "deg^2   min 1.000  max 4.000 deg"),
            std::string::npos)
      << r.output;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["relations"]["used"], 4);
  EXPECT_EQ(j["relations"]["skipped"], 1);
  EXPECT_EQ(j["relations"]["total"], 5);
  EXPECT_EQ(j["relations"]["tolerance_s"], 0.1);
  EXPECT_EQ(j["trajectory"]["poses"], 3);
  EXPECT_NEAR(j["translational"]["abs_mean_m"].get<double>(), 2.5, 1e-9);
  EXPECT_NEAR(j["translational"]["abs_std_m"].get<double>(), std::sqrt(5.0 / 3.0), 1e-9);
  EXPECT_NEAR(j["translational"]["sq_mean_m2"].get<double>(), 7.5, 1e-9);
  EXPECT_NEAR(j["translational"]["sq_std_m2"].get<double>(), std::sqrt(43.0), 1e-9);
  EXPECT_NEAR(j["translational"]["min_m"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["translational"]["max_m"].get<double>(), 4.0, 1e-9);
  EXPECT_NEAR(j["rotational"]["abs_mean_deg"].get<double>(), 2.5, 1e-9);
  EXPECT_NEAR(j["rotational"]["sq_std_deg2"].get<double>(), std::sqrt(43.0), 1e-9);
  EXPECT_NEAR(j["rotational"]["max_deg"].get<double>(), 4.0, 1e-9);

  // A wider tolerance takes the pose at 1 s (or 2 s) for t2 = 1.5 too.
  const CliRun wide = run("relations '" + traj.string() + "' '" + relations.string() +
                          "' --tolerance 0.5 --json -");
  ASSERT_EQ(wide.status, 0) << wide.output;
  EXPECT_NE(wide.output.find("relations: 5 used, 0 skipped (tolerance 0.500 s)"), std::string::npos)
      << wide.output;
  EXPECT_NE(wide.output.find("\"used\": 5"), std::string::npos) << wide.output;
}

// --errors: one line per relation used, in file order, with its errors and the poses taken.
TEST(EvalCli, RelationsErrorsFileListsEveryRelationUsed) {
  const testing::TempDir dir;
  const auto traj = dir.write("traj.txt", kRelTraj);
  const auto relations = dir.write("rel.relations", kRelations);
  const auto errors = dir.path() / "errors.txt";
  const CliRun r = run("relations '" + traj.string() + "' '" + relations.string() + "' --errors '" +
                       errors.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(errors);
  std::string line;
  std::vector<double> trans;
  std::vector<double> rot;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    double t1 = 0, t2 = 0, e = 0, d = 0, x1 = 0, y1 = 0, x2 = 0, y2 = 0;
    ASSERT_TRUE(f >> t1 >> t2 >> e >> d >> x1 >> y1 >> x2 >> y2) << line;
    trans.push_back(e);
    rot.push_back(d);
  }
  // The four relations used (errors 1, 2, 3, 4 m and degrees, in file order).
  ASSERT_EQ(trans.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(trans[i], static_cast<double>(i + 1), 1e-4);
    EXPECT_NEAR(rot[i], static_cast<double>(i + 1), 1e-3);
  }
  const CliRun bad = run("relations '" + traj.string() + "' '" + relations.string() +
                         "' --errors '" + (dir.path() / "no" / "such" / "dir.txt").string() + "'");
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("cannot open for writing"), std::string::npos) << bad.output;
}

TEST(EvalCli, RelationsBadInputExitsTwoNamingFileAndLine) {
  const testing::TempDir dir;
  const auto traj = dir.write("traj.txt", kRelTraj);
  const auto relations = dir.write("rel.relations", kRelations);
  const auto bad = dir.write("bad.relations", "0 1 1 0 0 0 0 0\n\n0 1 1 0 0 0 0\n");
  CliRun r = run("relations '" + traj.string() + "' '" + bad.string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string() + ":3: expected 8 fields"), std::string::npos) << r.output;

  const auto nan = dir.write("nan.relations", "0 1 nan 0 0 0 0 0\n");
  r = run("relations '" + traj.string() + "' '" + nan.string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(nan.string() + ":1: field 3 (x) is not a finite number"),
            std::string::npos)
      << r.output;

  const auto bad_traj = dir.write("bad.txt", "0 0 0 0\n1 1 0 x\n");
  r = run("relations '" + bad_traj.string() + "' '" + relations.string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(bad_traj.string() + ":2: field 4 (theta)"), std::string::npos)
      << r.output;

  r = run("relations '" + traj.string() + "' '" + (dir.path() / "absent").string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("absent: cannot open"), std::string::npos) << r.output;

  EXPECT_EQ(run("relations '" + traj.string() + "'").status, 2);
  EXPECT_EQ(run("relations a b --tolerance -1").status, 2);
}

// The benchmark's Intel relations against a trajectory chained along a spanning tree of
// them, its timestamps written as the relations' (6 decimals) and then with too few digits.
TEST(EvalCli, RelationsOnTheIntelBenchmark) {
  const auto file = std::filesystem::path(SENSORNET_DATA_DIR) / "benchmark" / "intel.relations";
  ASSERT_TRUE(std::filesystem::exists(file)) << "missing " << file.string();
  const Trajectory tree = testing::spanning_tree_trajectory(read_relations(file));
  const testing::TempDir dir;
  const auto traj = dir.write("tree.txt", testing::trajectory_text(tree, 6));
  const auto json = dir.path() / "out.json";
  const CliRun r = run("relations '" + traj.string() + "' '" + file.string() + "' --json '" +
                       json.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("relations: 2984 used, 0 skipped (tolerance 0.100 s)"), std::string::npos)
      << r.output;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["relations"]["used"], 2984);
  EXPECT_EQ(j["trajectory"]["poses"], tree.poses.size());
  EXPECT_NEAR(j["translational"]["min_m"].get<double>(), 0.0, 1e-9);  // the tree's relations
  EXPECT_NEAR(j["rotational"]["min_deg"].get<double>(), 0.0, 1e-7);
  // What remains is the relations' own inconsistency around the loops they close (the
  // figures from an independent script over the same tree, with Python's statistics.stdev).
  const nlohmann::json& t = j["translational"];
  EXPECT_NEAR(t["abs_mean_m"].get<double>(), 0.016323662878113578, 1e-9);
  EXPECT_NEAR(t["abs_std_m"].get<double>(), 0.04190298387515221, 1e-9);
  EXPECT_NEAR(t["sq_mean_m2"].get<double>(), 0.002021733602447277, 1e-9);
  EXPECT_NEAR(t["sq_std_m2"].get<double>(), 0.021884439168900496, 1e-9);
  EXPECT_NEAR(t["max_m"].get<double>(), 0.6442353646319439, 1e-9);
  const nlohmann::json& rot = j["rotational"];
  EXPECT_NEAR(rot["abs_mean_deg"].get<double>(), 0.22502629388785952, 1e-7);
  EXPECT_NEAR(rot["abs_std_deg"].get<double>(), 0.5107196532103192, 1e-7);
  EXPECT_NEAR(rot["sq_mean_deg2"].get<double>(), 0.31138398606919837, 1e-7);
  EXPECT_NEAR(rot["sq_std_deg2"].get<double>(), 2.341390997972147, 1e-7);
  EXPECT_NEAR(rot["max_deg"].get<double>(), 9.861480690987984, 1e-7);

  // Unix times with 6 significant digits (an ostream's default): 976052905.167303 becomes
  // 9.76053e+08, and no pose is near any relation.
  const auto coarse = dir.write("coarse.txt", testing::trajectory_text(tree, -1));
  const CliRun c = run("relations '" + coarse.string() + "' '" + file.string() + "'");
  EXPECT_EQ(c.status, 2) << c.output;
  EXPECT_NE(c.output.find("none of the 2984 relations has a trajectory pose within 0.100 s"),
            std::string::npos)
      << c.output;
  EXPECT_NE(c.output.find("too few digits"), std::string::npos) << c.output;
}

}  // namespace
}  // namespace sensornet::eval

#include "sensornet/eval/trajectory.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "eval_test_util.hpp"

namespace sensornet::eval {
namespace {

Trajectory parse(const std::string& text) {
  std::istringstream in(text);
  return parse_trajectory(in, "traj.txt");
}

// The message of the TrajectoryFileError that parsing `text` throws ("" if none).
std::string error_of(const std::string& text, std::size_t* line = nullptr) {
  try {
    parse(text);
  } catch (const TrajectoryFileError& e) {
    if (line != nullptr) *line = e.line();
    EXPECT_EQ(e.file(), "traj.txt");
    return e.what();
  }
  return "";
}

TEST(EvalTrajectoryFile, ReadsPosesSkipsCommentsBlankLinesAndExtraColumns) {
  const Trajectory t = parse(
      "# timestamp x y theta\n"
      "\n"
      "1.5 2.25 -3.0 0.5\n"
      "   \t\n"
      "2.5 1e1 -0.125 -3.1 extra 7 columns  # trailing comment\n"
      "3 4 5 6 # x\r\n");
  ASSERT_EQ(t.poses.size(), 3U);
  EXPECT_EQ(t.name, "traj.txt");
  EXPECT_DOUBLE_EQ(t.poses[0].t, 1.5);
  EXPECT_DOUBLE_EQ(t.poses[0].x, 2.25);
  EXPECT_DOUBLE_EQ(t.poses[0].y, -3.0);
  EXPECT_DOUBLE_EQ(t.poses[0].theta, 0.5);
  EXPECT_DOUBLE_EQ(t.poses[1].x, 10.0);
  EXPECT_DOUBLE_EQ(t.poses[1].y, -0.125);
  EXPECT_DOUBLE_EQ(t.poses[1].theta, -3.1);
  EXPECT_DOUBLE_EQ(t.poses[2].theta, 6.0);
  EXPECT_EQ(t.lines, (std::vector<std::size_t>{3, 5, 6}));
}

TEST(EvalTrajectoryFile, NonNumberNamesFileLineAndField) {
  std::size_t line = 0;
  const std::string message = error_of("# header\n1 2 3 4\n2 abc 3 4\n", &line);
  EXPECT_EQ(line, 3U);
  EXPECT_EQ(message.rfind("traj.txt:3: ", 0), 0U) << message;
  EXPECT_NE(message.find("field 2 (x)"), std::string::npos) << message;
  EXPECT_NE(message.find("'abc'"), std::string::npos) << message;
}

TEST(EvalTrajectoryFile, NumberWithTrailingJunkIsRejected) {
  std::size_t line = 0;
  const std::string message = error_of("1 2 3 0.5rad\n", &line);
  EXPECT_EQ(line, 1U);
  EXPECT_NE(message.find("traj.txt:1: field 4 (theta)"), std::string::npos) << message;
}

TEST(EvalTrajectoryFile, NonFiniteIsRejected) {
  EXPECT_NE(error_of("1 2 3 4\nnan 2 3 4\n").find("traj.txt:2: field 1 (timestamp)"),
            std::string::npos);
  EXPECT_NE(error_of("1 inf 3 4\n").find("traj.txt:1: field 2"), std::string::npos);
}

TEST(EvalTrajectoryFile, TooFewFieldsNamesFileAndLine) {
  std::size_t line = 0;
  const std::string message = error_of("1 2 3 4\n\n2 3 4 # theta missing\n", &line);
  EXPECT_EQ(line, 3U);
  EXPECT_EQ(message.rfind("traj.txt:3: ", 0), 0U) << message;
  EXPECT_NE(message.find("found 3"), std::string::npos) << message;
}

TEST(EvalTrajectoryFile, NoPosesIsAnError) {
  EXPECT_EQ(error_of("# only a comment\n\n"), "traj.txt: no poses");
}

TEST(EvalTrajectoryFile, ReadFromDiskAndMissingFile) {
  const testing::TempDir dir;
  const auto file = dir.write("t.txt", "0 1 2 3\n1 2 3 4\n");
  const Trajectory t = read_trajectory(file);
  EXPECT_EQ(t.name, file.string());
  EXPECT_EQ(t.poses.size(), 2U);
  const auto bad = dir.write("bad.txt", "0 1 2 3\n1 2 x 4\n");
  try {
    read_trajectory(bad);
    FAIL() << "no error";
  } catch (const TrajectoryFileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad.string() + ":2: ", 0), 0U) << e.what();
  }
  EXPECT_THROW(read_trajectory(dir.path() / "absent.txt"), TrajectoryFileError);
}

}  // namespace
}  // namespace sensornet::eval

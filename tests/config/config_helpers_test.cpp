// The shared checks and readers of sensornet_config (checks.hpp): every error names the
// file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "sensornet/config/checks.hpp"

namespace sensornet::config {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ConfigHelpers, OneOfAcceptsListedValuesAndNamesARejectedOne) {
  const auto check = one_of({"sim", "hokuyo", "carmen"});
  EXPECT_EQ(check("sim"), "");
  EXPECT_EQ(check("carmen"), "");
  EXPECT_EQ(check("laser"), "must be one of sim, hokuyo, carmen (is 'laser')");

  const auto root = ConfigNode::load_string("source: {type: laser}\n", "s.yaml");
  const auto e = error_of([&] { (void)root["source"].get("type", std::string("sim"), check); });
  EXPECT_TRUE(contains(e, "s.yaml: source.type: must be one of sim, hokuyo, carmen (is 'laser')"))
      << e;
  EXPECT_EQ(root["source"].get("absent", std::string("sim"), check), "sim");
}

TEST(ConfigHelpers, LogLevelNotEmptyFiniteAndIntRange) {
  EXPECT_EQ(log_level()("warn"), "");
  EXPECT_TRUE(contains(log_level()("loud"), "(is 'loud')"));
  EXPECT_EQ(not_empty("x"), "");
  EXPECT_EQ(not_empty(""), "must not be empty");
  EXPECT_EQ(finite(1.5), "");
  EXPECT_EQ(finite(std::nan("")), "must be finite");
  EXPECT_EQ(finite(INFINITY), "must be finite");
  EXPECT_EQ(int_range(1, 10)(1), "");
  EXPECT_EQ(int_range(1, 10)(10), "");
  EXPECT_EQ(int_range(1, 10)(11), "must be in [1, 10]");

  const auto root = ConfigNode::load_string("id: ''\n", "t.yaml");
  const auto e = error_of([&] { (void)root.require<std::string>("id", not_empty); });
  EXPECT_TRUE(contains(e, "t.yaml: id: must not be empty")) << e;
}

TEST(ConfigHelpers, ResolveKeepsAbsolutePathsAndTakesRelativeOnesFromTheBase) {
  EXPECT_EQ(resolve("/data/world.log", "/etc/sensornet"), std::filesystem::path("/data/world.log"));
  EXPECT_EQ(resolve("world.log", "/etc/sensornet"),
            std::filesystem::path("/etc/sensornet/world.log"));
  EXPECT_EQ(resolve("../data/./world.log", "/etc/sensornet"),
            std::filesystem::path("/etc/data/world.log"));
  EXPECT_EQ(resolve("world.log", ""), std::filesystem::path("world.log"));

  const auto root = ConfigNode::load_string("a: maps/a.yaml\nb: ''\nc: /x/c.yaml\n", "t.yaml");
  EXPECT_EQ(read_path(root, "a", "/cfg"), std::filesystem::path("/cfg/maps/a.yaml"));
  EXPECT_EQ(read_path(root, "b", "/cfg"), std::filesystem::path());
  EXPECT_EQ(read_path(root, "c", "/cfg"), std::filesystem::path("/x/c.yaml"));
  EXPECT_EQ(read_path(root, "absent", "/cfg"), std::filesystem::path());
  EXPECT_NO_THROW(root.reject_unknown());
}

TEST(ConfigHelpers, ReadPoseReadsThreeNumbersOrFallsBack) {
  const auto root = ConfigNode::load_string("pose: [1, -2.5, 0.25]\n", "p.yaml");
  EXPECT_EQ(read_pose(root, "pose", {}), (Pose2D{1.0, -2.5, 0.25}));
  EXPECT_EQ(require_pose(root, "pose"), (Pose2D{1.0, -2.5, 0.25}));
  EXPECT_EQ(read_pose(root, "mounting", Pose2D{0.1, 0.2, 0.3}), (Pose2D{0.1, 0.2, 0.3}));
  EXPECT_NO_THROW(root.reject_unknown());
  const auto e = error_of([&] { (void)require_pose(root, "guess"); });
  EXPECT_TRUE(contains(e, "p.yaml: guess: is required")) << e;
}

TEST(ConfigHelpers, ReadPoseRejectsWrongLengthsNaNAndNonNumbersNamingTheKey) {
  for (const std::string value : {"[1, 2]", "[1, 2, 3, 4]", "[]", "[1, .nan, 0]", "[.inf, 0, 0]",
                                  "[1, 2, x]", "oops", "{x: 1, y: 2, theta: 0}"}) {
    SCOPED_TRACE(value);
    const auto root = ConfigNode::load_string("unit: {pose: " + value + "}\n", "bad.yaml");
    const auto e = error_of([&] { (void)read_pose(root["unit"], "pose", {}); });
    EXPECT_TRUE(contains(e, "bad.yaml: unit.pose: ")) << e;
    EXPECT_EQ(error_of([&] { (void)require_pose(root["unit"], "pose"); }), e);
  }
  const auto root = ConfigNode::load_string("pose: [1, 2]\nguess: [0, .nan, 0]\n", "s.yaml");
  EXPECT_EQ(error_of([&] { (void)read_pose(root, "pose", {}); }),
            "s.yaml: pose: expected [x, y, theta] (three finite numbers)");
  EXPECT_EQ(error_of([&] { (void)require_pose(root, "guess", "sensor 's0': "); }),
            "s.yaml: guess: sensor 's0': expected [x, y, theta] (three finite numbers)");
}

}  // namespace
}  // namespace sensornet::config

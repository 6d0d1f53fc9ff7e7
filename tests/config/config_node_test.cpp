#include "sensornet/config/config_node.hpp"

#include <gtest/gtest.h>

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

TEST(ConfigNode, ReadsValuesWithDefaultsForAbsentKeys) {
  auto root = ConfigNode::load_string("a: 3\nmap: {resolution: 0.1}\nlist: [1, 2]\n", "t.yaml");
  EXPECT_EQ(root.get("a", 1), 3);
  EXPECT_EQ(root.get("b", 7), 7);
  EXPECT_DOUBLE_EQ(root["map"].get("resolution", 0.05), 0.1);
  EXPECT_DOUBLE_EQ(root["map"].get("size", 12.0), 12.0);
  EXPECT_EQ(root.get("list", std::vector<int>{}), (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(root["absent"].get("x", 2.5), 2.5);
  EXPECT_NO_THROW(root.reject_unknown());
}

TEST(ConfigNode, UnknownKeysAreNamedWithTheirPath) {
  auto root =
      ConfigNode::load_string("map: {resolution: 0.1, resolutoin: 2}\nextra: 1\n", "s.yaml");
  (void)root["map"].get("resolution", 0.05);
  const std::string e = error_of([&] { root.reject_unknown(); });
  EXPECT_NE(e.find("s.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("map.resolutoin"), std::string::npos) << e;
  EXPECT_NE(e.find("extra"), std::string::npos) << e;
}

TEST(ConfigNode, BadValuesNameTheKeyAndWhatIsWrong) {
  auto root = ConfigNode::load_string("map: {resolution: -1, size: abc}\n", "s.yaml");
  EXPECT_EQ(error_of([&] { (void)root["map"].get("resolution", 0.05, Check<double>(positive)); }),
            "s.yaml: map.resolution: must be > 0");
  const std::string e = error_of([&] { (void)root["map"].get("size", 1.0); });
  EXPECT_NE(e.find("map.size: has the wrong type (line 1)"), std::string::npos) << e;
  EXPECT_NE(
      error_of([&] { (void)root.require<std::string>("node_id"); }).find("node_id: is required"),
      std::string::npos);
}

// Issue 17: `? [x, y]` then `: 1` aborted three binaries (an uncaught conversion of the
// key); a bare value or a list ran on the defaults.
TEST(ConfigNode, AKeyThatIsNotANameAndATopLevelThatIsNotAMappingAreErrors) {
  auto root = ConfigNode::load_string("a: 1\nmap:\n  ? [x, y]\n  : 1\n", "k.yaml");
  (void)root.get("a", 0);
  (void)root["map"];
  EXPECT_EQ(error_of([&] { root.reject_unknown(); }),
            "k.yaml: map: a key must be a plain name, not a list (line 3, column 5)");
  auto top = ConfigNode::load_string("? {x: 1}\n: 2\n", "t.yaml");
  EXPECT_EQ(error_of([&] { top.reject_unknown(); }),
            "t.yaml: (top level): a key must be a plain name, not a mapping (line 1, column 3)");
  EXPECT_EQ(error_of([] { (void)ConfigNode::load_string("just a value\n", "s.yaml"); }),
            "s.yaml: the top level must be a mapping of keys, not a single value (line 1)");
  EXPECT_EQ(error_of([] { (void)ConfigNode::load_string("- a\n- b\n", "l.yaml"); }),
            "l.yaml: the top level must be a mapping of keys, not a list (line 1)");
  EXPECT_EQ(error_of([] { (void)ConfigNode::load_string("", "e.yaml"); }), "");  // defaults
}

TEST(ConfigNode, FileErrorsNameTheFile) {
  EXPECT_NE(error_of([] {
              (void)ConfigNode::load_file("/nonexistent/x.yaml");
            }).find("/nonexistent/x.yaml"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              (void)ConfigNode::load_string("a: [1, 2", "broken.yaml");
            }).find("broken.yaml: not valid YAML"),
            std::string::npos);
}

}  // namespace
}  // namespace sensornet::config

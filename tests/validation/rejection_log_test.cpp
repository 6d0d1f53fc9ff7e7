// RejectionLog: counted per reason, the last one named with its source, and the counters
// NodeStatus carries.

#include "sensornet/validation/rejection_log.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sensornet::validation {
namespace {

TEST(RejectionLog, CountsPerReasonAndNamesTheLast) {
  RejectionLog log;
  EXPECT_EQ(log.total(), 0U);
  log.record("scan", "s0", {"scan.ranges", "3 NaN ranges"});
  log.record("scan", "s0", {"scan.ranges", "1 NaN ranges"});
  log.record("local map", "s1", {"map.origin", "origin (1e12, 0, 0)"});
  EXPECT_EQ(log.total(), 3U);
  EXPECT_EQ(log.by_reason().at("scan.ranges"), 2U);
  EXPECT_EQ(log.by_reason().at("map.origin"), 1U);
  EXPECT_EQ(log.last(), "local map from 's1': origin (1e12, 0, 0)");
  std::vector<Counter> c;
  log.append_counters(c);
  ASSERT_EQ(c.size(), 3U);
  EXPECT_EQ(c[0], (Counter{"rejected_inputs", 3}));
  EXPECT_EQ(c[1], (Counter{"rejected.map.origin", 1}));
  EXPECT_EQ(c[2], (Counter{"rejected.scan.ranges", 2}));
}

TEST(RejectionLog, AHostileSourceNameIsCutAndMadePrintable) {
  RejectionLog log;
  log.record("scan", std::string(100000, 'x') + "\n\x1b[2J", {"scan.id", "bad"});
  EXPECT_LT(log.last().size(), 200U);
  EXPECT_EQ(log.last().find('\n'), std::string::npos);
  // Thousands of invented ids: each counted, memory bounded (nothing to observe but that it
  // finishes and counts).
  for (int i = 0; i < 10000; ++i) log.record("scan", "id" + std::to_string(i), {"scan.id", "x"});
  EXPECT_EQ(log.by_reason().at("scan.id"), 10001U);
}

}  // namespace
}  // namespace sensornet::validation

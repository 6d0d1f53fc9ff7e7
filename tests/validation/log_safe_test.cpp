// Peer names on their way into logs: truncated, control characters replaced, and the set
// of first-seen names bounded however many a peer invents.

#include "sensornet/validation/log_safe.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sensornet::validation {
namespace {

TEST(Printable, ShortNamesPassControlCharactersDoNot) {
  EXPECT_EQ(printable("s-corridor"), "s-corridor");
  EXPECT_EQ(printable(std::string("a\nb\0c\x7f", 6)), "a?b?c?");
  EXPECT_EQ(printable(""), "");
}

TEST(Printable, LongNamesAreCutAtTheLimit) {
  const std::string id(1 << 20, 'x');
  const std::string out = printable(id);
  EXPECT_EQ(out.size(), kMaxPrintable + 3);
  EXPECT_EQ(out.substr(kMaxPrintable), "...");
  EXPECT_EQ(printable(std::string(kMaxPrintable, 'y')), std::string(kMaxPrintable, 'y'));
}

TEST(FirstSeen, TrueOncePerKeyAndTag) {
  FirstSeen seen;
  EXPECT_TRUE(seen.first("s1"));
  EXPECT_FALSE(seen.first("s1"));
  EXPECT_TRUE(seen.first("s1", "stamp"));
  EXPECT_FALSE(seen.first("s1", "stamp"));
  EXPECT_TRUE(seen.first("s1", "ranges"));
  EXPECT_TRUE(seen.first("s2", "stamp"));
  EXPECT_EQ(seen.size(), 4U);
}

TEST(FirstSeen, BoundedHoweverManyKeysArrive) {
  FirstSeen seen(100);
  int firsts = 0;
  for (int i = 0; i < 10000; ++i) firsts += seen.first("id-" + std::to_string(i)) ? 1 : 0;
  EXPECT_EQ(firsts, 100);
  EXPECT_EQ(seen.size(), 100U);
  EXPECT_FALSE(seen.first("brand-new"));  // full: reads as seen
}

TEST(FirstSeen, MegabyteKeysAreKeptCut) {
  FirstSeen seen;
  // Two ids that differ past the cut are one name in the log, and one key.
  EXPECT_TRUE(seen.first(std::string(1 << 20, 'a') + "1"));
  EXPECT_FALSE(seen.first(std::string(1 << 20, 'a') + "2"));
}

}  // namespace
}  // namespace sensornet::validation

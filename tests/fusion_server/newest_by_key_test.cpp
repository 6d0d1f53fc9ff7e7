// fusion_server's local-map hand-over: the newest map of every sensor survives however
// many maps arrive between two steps, and a peer inventing ids cannot grow the store.

#include "sensornet/fusion_server/newest_by_key.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <thread>

namespace sensornet::fusion_server {
namespace {

std::string id(int i) { return "s" + std::to_string(i); }

// 200 sensors, each sending 10 maps while one step runs: 2000 arrivals, 200 kept, each
// sensor's last. (One queue of 64 for all of them, the hand-over before, kept the last 64
// arrivals: 136 of the 200 sensors lost their maps.)
TEST(NewestByKey, EverySourcesNewestSurvivesALongStep) {
  NewestByKey<int> store(4096);
  for (int round = 0; round < 10; ++round)
    for (int s = 0; s < 200; ++s) EXPECT_TRUE(store.offer(id(s), round * 1000 + s));
  const auto kept = store.take();
  ASSERT_EQ(kept.size(), 200U);
  for (int s = 0; s < 200; ++s) EXPECT_EQ(kept.at(id(s)), 9000 + s);
  EXPECT_TRUE(store.take().empty());
}

TEST(NewestByKey, NewKeysPastTheBoundAreRefusedUntilTheNextTake) {
  NewestByKey<int> store(3);
  EXPECT_TRUE(store.offer("a", 1));
  EXPECT_TRUE(store.offer("b", 1));
  EXPECT_TRUE(store.offer("c", 1));
  EXPECT_FALSE(store.offer("d", 1));  // a fourth id
  EXPECT_TRUE(store.offer("a", 2));   // a known one is still replaced
  auto kept = store.take();
  EXPECT_EQ(kept.size(), 3U);
  EXPECT_EQ(kept.at("a"), 2);
  EXPECT_EQ(kept.count("d"), 0U);
  EXPECT_TRUE(store.offer("d", 2));
  kept = store.take();
  ASSERT_EQ(kept.size(), 1U);
  EXPECT_EQ(kept.at("d"), 2);
}

// Offers on one thread, takes on another: whatever was taken between, the last take after
// the offers end holds every key's last value or the key's last value was taken earlier.
TEST(NewestByKey, TakesBetweenOffersFromAnotherThreadLoseNoLastValue) {
  NewestByKey<int> store(4096);
  constexpr int kKeys = 50, kRounds = 200;
  std::thread producer([&] {
    for (int round = 0; round < kRounds; ++round)
      for (int s = 0; s < kKeys; ++s) store.offer(id(s), int{round});
  });
  std::map<std::string, int> last;
  auto drain = [&] {
    for (const auto& [k, v] : store.take()) {
      auto [it, inserted] = last.try_emplace(k, v);
      EXPECT_TRUE(inserted || v >= it->second) << k;  // never an older value after a newer
      it->second = v;
    }
  };
  for (int i = 0; i < 1000; ++i) drain();
  producer.join();
  drain();
  ASSERT_EQ(last.size(), static_cast<std::size_t>(kKeys));
  for (const auto& [k, v] : last) EXPECT_EQ(v, kRounds - 1) << k;
}

}  // namespace
}  // namespace sensornet::fusion_server

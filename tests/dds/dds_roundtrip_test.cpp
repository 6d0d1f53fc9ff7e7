// Every topic type through each vendor in one process: two participants, every
// field compared exactly, two keys per topic, a 2000x2000 OccupancyGrid among them.

#include <gtest/gtest.h>
#include <unistd.h>

#include <future>
#include <map>
#include <optional>
#include <string>
#include <thread>

#include "sensornet/testing/exchange.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "vendor_param.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;

dds::ParticipantOptions options_for(dds::Vendor vendor, uint32_t domain, const char* name) {
  dds::ParticipantOptions o = testing::loopback_options(vendor, domain, name);
  return o;
}

struct Pipe {
  Pipe() { EXPECT_EQ(::pipe(fds), 0); }
  ~Pipe() {
    ::close(fds[0]);
    ::close(fds[1]);
  }
  int fds[2] = {-1, -1};
};

// Runs writer on `writer_vendor` and reader on `reader_vendor`, both in this process.
std::string exchange(dds::Vendor writer_vendor, dds::Vendor reader_vendor) {
  testing::DomainLease domain;
  dds::Participant writer_p(options_for(writer_vendor, domain.id(), "writer"));
  dds::Participant reader_p(options_for(reader_vendor, domain.id(), "reader"));
  testing::ExchangeOptions options;
  Pipe done;
  auto writer = std::async(std::launch::async,
                           [&] { return testing::run_writer(writer_p, options, done.fds[0]); });
  const std::string result = testing::run_reader(reader_p, options, done.fds[1]);
  EXPECT_EQ(writer.get(), "");
  return result;
}

class RoundTrip : public ::testing::TestWithParam<dds::Vendor> {};

TEST_P(RoundTrip, EveryTypeArrivesWithEveryFieldEqual) {
  EXPECT_EQ(exchange(GetParam(), GetParam()), "ok");
}

TEST_P(RoundTrip, LateJoiningReaderGetsTheLastMapOfEachKey) {
  testing::DomainLease domain;
  dds::Participant writer_p(options_for(GetParam(), domain.id(), "map_writer"));
  auto writer = writer_p.create_writer(topics::kSensorMap);
  testing::FixtureOptions small{.grid_width = 120, .grid_height = 80};
  // Two maps per key: transient-local keep-last 1 must hand over only the second.
  for (const char* key : {"alpha", "beta"}) {
    auto first = testing::make_fixture<OccupancyGrid>(key, small);
    first.header.stamp.sec = 1;
    writer.write(first);
    writer.write(testing::make_fixture<OccupancyGrid>(key, small));
  }
  ASSERT_EQ(writer.matched_readers(), 0);

  for (dds::Vendor reader_vendor : {GetParam(), dds::other(GetParam())}) {
    SCOPED_TRACE(std::string("late reader on ") + std::string(dds::to_string(reader_vendor)));
    dds::Participant reader_p(options_for(reader_vendor, domain.id(), "late_reader"));
    auto reader = reader_p.create_reader(topics::kSensorMap);
    std::map<std::string, OccupancyGrid> got;
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (got.size() < 2 && std::chrono::steady_clock::now() < deadline) {
      reader.wait(100ms);
      for (auto& s : reader.take()) got[s.data.map_id] = std::move(s.data);
    }
    ASSERT_EQ(got.size(), 2U);
    for (const char* key : {"alpha", "beta"}) {
      EXPECT_EQ(got[key], testing::make_fixture<OccupancyGrid>(key, small)) << key;
    }
    EXPECT_EQ(reader.received(), 2U) << "an overwritten map was delivered";
  }
}

// robot/submap holds one instance per finished submap, hundreds on a long run, and a
// fusion_server joining late needs every one: neither vendor may cap the instances (Fast
// DDS's default is 10) on the writer or on the reader.
TEST_P(RoundTrip, LateJoiningReaderGetsEveryFinishedSubmap) {
  constexpr int kSubmaps = 40;
  testing::DomainLease domain;
  dds::Participant writer_p(options_for(GetParam(), domain.id(), "submap_writer"));
  auto writer = writer_p.create_writer(topics::kRobotSubmap);
  auto graph_writer = writer_p.create_writer(topics::kRobotGraph);
  testing::FixtureOptions small{.grid_width = 60, .grid_height = 40};
  auto submap = [&](int i) {
    auto g = testing::make_fixture<OccupancyGrid>("robot/submap/" + std::to_string(i), small);
    g.header.frame_id = g.map_id;
    return g;
  };
  for (int i = 0; i < kSubmaps; ++i) writer.write(submap(i));
  graph_writer.write(testing::make_fixture<RobotGraph>("robot"));
  ASSERT_EQ(writer.matched_readers(), 0);

  for (dds::Vendor reader_vendor : {GetParam(), dds::other(GetParam())}) {
    SCOPED_TRACE(std::string("late reader on ") + std::string(dds::to_string(reader_vendor)));
    dds::Participant reader_p(options_for(reader_vendor, domain.id(), "late_reader"));
    auto reader = reader_p.create_reader(topics::kRobotSubmap, {.queue_capacity = 2 * kSubmaps});
    auto graph_reader = reader_p.create_reader(topics::kRobotGraph);
    std::map<std::string, OccupancyGrid> got;
    std::optional<RobotGraph> graph;
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while ((got.size() < kSubmaps || !graph) && std::chrono::steady_clock::now() < deadline) {
      reader.wait(100ms);
      for (auto& s : reader.take()) got[s.data.map_id] = std::move(s.data);
      for (auto& s : graph_reader.take()) graph = std::move(s.data);
    }
    ASSERT_EQ(got.size(), static_cast<std::size_t>(kSubmaps));
    for (int i = 0; i < kSubmaps; ++i) {
      const auto want = submap(i);
      EXPECT_EQ(got[want.map_id], want) << want.map_id;
    }
    EXPECT_EQ(reader.received(), static_cast<uint64_t>(kSubmaps));
    ASSERT_TRUE(graph.has_value());
    EXPECT_EQ(*graph, testing::make_fixture<RobotGraph>("robot"));
  }
}

INSTANTIATE_TEST_SUITE_P(Vendors, RoundTrip, testing::all_vendors(), testing::vendor_name);

TEST(CrossVendorInProcess, BothVendorsLinkIntoOneProcessAndInteroperate) {
  EXPECT_EQ(exchange(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds), "ok");
}

}  // namespace
}  // namespace sensornet

// sensornet-bridge with the client Foxglove itself uses (@foxglove/ws-protocol, via
// tests/bridge/js/ws_check.cjs): on one vendor the system's topics, on the other the bridge;
// a client that connects after the maps and the estimate were published gets every channel
// advertised and, at once, the latched messages, which decode to what was published; a client
// that sends garbage is closed and the next one is served as before.

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/dds/topics.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/fixtures.hpp"
#include "sensornet/testing/test_domain.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
using Json = nlohmann::json;

struct ClientRun {
  int exit_code = -1;
  std::string output;
  std::map<std::string, Json> messages;  // by topic
  std::vector<std::string> advertised;
};

ClientRun client(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"/usr/bin/env", "node", SENSORNET_WS_CHECK_JS};
  argv.insert(argv.end(), args.begin(), args.end());
  testing::ChildProcess p(argv, {.stderr_to_stdout = true});
  ClientRun r;
  r.output = p.read_all();
  r.exit_code = p.wait();
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    const Json j = Json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("event")) continue;
    if (j["event"] == "message") r.messages[j["topic"]] = j;
    if (j["event"] == "advertised") r.advertised = j["topics"].get<std::vector<std::string>>();
  }
  return r;
}

double sum_of(const std::vector<int8_t>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0, [](double a, int8_t b) { return a + b; });
}

class BridgeLive : public ::testing::TestWithParam<dds::Vendor> {};

TEST_P(BridgeLive, ALateClientGetsEveryChannelTheLatchedMessagesAndGarbageIsClosed) {
  const testing::DomainLease domain;
  const dds::Vendor system = GetParam();
  testing::ChildProcess bridge({SENSORNET_BRIDGE, "--dds",
                                std::string(dds::to_string(dds::other(system))), "--domain",
                                std::to_string(domain.id()), "--loopback", "--port", "0", "--stats",
                                "0", "--log-level", "warn"});
  const std::string first = bridge.read_line();
  ASSERT_EQ(first.rfind("bridge: ws://127.0.0.1:", 0), 0U) << first;
  const std::string url = first.substr(8);

  auto global =
      testing::make_fixture<OccupancyGrid>("robot", {.grid_width = 200, .grid_height = 120});
  global.map_id = "fusion";
  global.header.frame_id = "map";
  auto local = testing::make_fixture<OccupancyGrid>("s1", {.grid_width = 60, .grid_height = 40});
  local.header.frame_id = "s1";
  SensorPoseEstimate e;
  e.header = {Time::from_seconds(30.0), "map"};
  e.sensor_id = "s1";
  e.state = RegistrationState::kLocked;
  e.pose.pose = {1.25, -2.5, 0.75};
  e.reason = "test";
  {
    dds::Participant pub(testing::loopback_options(system, domain.id()));
    auto maps = pub.create_writer(topics::kGlobalMap);
    auto locals = pub.create_writer(topics::kSensorMap);
    auto poses = pub.create_writer(topics::kSensorPose);
    ASSERT_TRUE(maps.wait_for_matched(1, 30s));
    ASSERT_TRUE(locals.wait_for_matched(1, 30s));
    ASSERT_TRUE(poses.wait_for_matched(1, 30s));
    maps.write(global);
    locals.write(local);
    poses.write(e);
    // The bridge holds them (reliable, transient local): a client from now on is late.
    ASSERT_TRUE(maps.wait_for_acks(30s));
    ASSERT_TRUE(locals.wait_for_acks(30s));
    ASSERT_TRUE(poses.wait_for_acks(30s));

    const std::vector<std::string> wanted = {"/map",
                                             "sensornet/fusion/global_map",
                                             "/sensors/s1/local_map",
                                             "/sensors/s1/pose",
                                             "/sensors/scene",
                                             "/tf",
                                             "sensornet/fusion/sensor_pose"};
    std::vector<std::string> args = {SENSORNET_NPM_DIR, url};
    args.insert(args.end(), wanted.begin(), wanted.end());
    ClientRun a = client(args);
    if (a.exit_code == 77 || a.exit_code == 127) GTEST_SKIP() << "node or npm packages missing";
    ASSERT_EQ(a.exit_code, 0) << a.output;
    for (const std::string& t : wanted) ASSERT_TRUE(a.messages.count(t)) << t << "\n" << a.output;

    const Json& m = a.messages["/map"]["message"];
    EXPECT_EQ(a.messages["/map"]["schemaName"], "nav_msgs/msg/OccupancyGrid");
    EXPECT_EQ(m["info"]["width"], 200);
    EXPECT_EQ(m["info"]["height"], 120);
    EXPECT_EQ(m["data"]["length"], 200 * 120);
    EXPECT_EQ(m["data"]["sum"].get<double>(), sum_of(global.data));
    EXPECT_EQ(m["header"]["frame_id"], "map");
    const Json& raw = a.messages["sensornet/fusion/global_map"]["message"];
    EXPECT_EQ(raw["width"], 200);
    EXPECT_EQ(raw["data"]["sum"].get<double>(), sum_of(global.data));
    EXPECT_EQ(a.messages["/sensors/s1/local_map"]["message"]["data"]["sum"].get<double>(),
              sum_of(local.data));
    const Json& p = a.messages["/sensors/s1/pose"]["message"]["pose"]["pose"];
    EXPECT_EQ(p["position"]["x"].get<double>(), 1.25);
    EXPECT_EQ(p["position"]["y"].get<double>(), -2.5);
    EXPECT_NEAR(p["orientation"]["z"].get<double>(), std::sin(0.375), 1e-12);
    const Json& tf = a.messages["/tf"]["message"]["transforms"][0];
    EXPECT_EQ(tf["child_frame_id"], "s1");
    EXPECT_EQ(tf["transform"]["translation"]["x"].get<double>(), 1.25);
    const Json& entity = a.messages["/sensors/scene"]["message"]["entities"][0];
    EXPECT_EQ(entity["id"], "s1");
    EXPECT_EQ(entity["texts"][0]["text"], "s1 locked");

    // Garbage: closed with a policy error; the bridge goes on serving the next client.
    const ClientRun g = client({"--garbage", SENSORNET_NPM_DIR, url});
    ASSERT_EQ(g.exit_code, 0) << g.output;
    EXPECT_NE(g.output.find("\"code\":1008"), std::string::npos) << g.output;
    ClientRun b = client({SENSORNET_NPM_DIR, url, "/map", "/sensors/scene"});
    ASSERT_EQ(b.exit_code, 0) << b.output;
    EXPECT_EQ(b.messages["/map"]["message"]["data"]["sum"].get<double>(), sum_of(global.data));
  }
  bridge.terminate();
  const std::string rest = bridge.read_all();
  EXPECT_EQ(bridge.wait(), 0) << rest;
  EXPECT_NE(rest.find("1 closed for bad requests"), std::string::npos) << rest;
  EXPECT_NE(rest.find("3 clients"), std::string::npos) << rest;
}

// A client that stops reading: the kernel's buffers fill, then its queue in the bridge (1 MiB
// here), then the bridge drops frames for it alone and counts them; a client connecting after
// gets the newest map, and the bridge stops cleanly with the stalled one still connected.
// One vendor pair: the publisher waits for each map's acknowledgement (so that the bridge gets
// every one), and Fast DDS acknowledges a fragmented sample at its next heartbeat, seconds
// apart (issue 15); Cyclone DDS at once.
TEST(BridgeSlowClient, AClientThatStopsReadingLosesFramesAloneAndTheyAreCounted) {
  const testing::DomainLease domain;
  const dds::Vendor system = dds::Vendor::kCycloneDds;
  testing::ChildProcess bridge({SENSORNET_BRIDGE, "--dds",
                                std::string(dds::to_string(dds::other(system))), "--domain",
                                std::to_string(domain.id()), "--loopback", "--port", "0", "--stats",
                                "0", "--client-queue", "1", "--log-level", "warn"});
  const std::string first = bridge.read_line();
  ASSERT_EQ(first.rfind("bridge: ws://127.0.0.1:", 0), 0U) << first;
  const std::string url = first.substr(8);
  auto map =
      testing::make_fixture<OccupancyGrid>("fusion", {.grid_width = 500, .grid_height = 500});
  map.header.frame_id = "map";
  // Well past what loopback TCP buffers hold (a few MB each way) and the 1 MiB queue: 40 MB.
  constexpr int kMaps = 160;
  {
    dds::Participant pub(testing::loopback_options(system, domain.id()));
    auto maps = pub.create_writer(topics::kGlobalMap);
    ASSERT_TRUE(maps.wait_for_matched(1, 30s));
    maps.write(map);  // the channel exists once the bridge has had one
    ASSERT_TRUE(maps.wait_for_acks(30s));
    testing::ChildProcess stalled(
        {"/usr/bin/env", "node", SENSORNET_WS_CHECK_JS, "--stall", SENSORNET_NPM_DIR, url, "/map"},
        {.stderr_to_stdout = true});
    std::string said;
    if (!stalled.read_until("\"stalled\"", said)) {
      const int rc = stalled.wait();
      if (rc == 77 || rc == 127) GTEST_SKIP() << "node or npm packages missing";
      FAIL() << said;
    }
    for (int i = 1; i <= kMaps; ++i) {
      map.data[0] = static_cast<int8_t>(i % 100);
      map.header.stamp = Time::from_seconds(100.0 + i);
      maps.write(map);
      ASSERT_TRUE(maps.wait_for_acks(30s)) << i;
    }
    ClientRun late = client({SENSORNET_NPM_DIR, url, "/map"});
    ASSERT_EQ(late.exit_code, 0) << late.output;
    EXPECT_EQ(late.messages["/map"]["message"]["data"]["sum"].get<double>(), sum_of(map.data));
    bridge.terminate();
    const std::string rest = bridge.read_all();
    EXPECT_EQ(bridge.wait(), 0) << rest;
    const auto at = rest.find(" frames sent, ");
    ASSERT_NE(at, std::string::npos) << rest;
    const uint64_t dropped = std::stoull(rest.substr(at + 14));
    std::printf("%s\n", rest.c_str());
    EXPECT_GT(dropped, 0U) << rest;
    // Every map for the stalled client's subscription is either sent (into its buffers) or
    // dropped; the late client got its one.
    EXPECT_LE(dropped, static_cast<uint64_t>(kMaps)) << rest;
    stalled.send_signal(SIGKILL);
    const std::string stalled_said = stalled.read_all();
    stalled.wait();
    EXPECT_EQ(stalled_said.find("FAIL"), std::string::npos) << said << stalled_said;
  }
}

INSTANTIATE_TEST_SUITE_P(Vendors, BridgeLive,
                         ::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds),
                         [](const auto& p) { return std::string(dds::to_string(p.param)); });

}  // namespace
}  // namespace sensornet

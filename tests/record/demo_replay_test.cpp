// Record a demo run, replay it into a fresh robot_node and fusion_server at 10x, as fast as
// possible and at 1x: every replay must lock every sensor where the live run did.
//
// The live run is deploy/demo.sh itself (with sensornet-record in it), shortened: the first
// SENSORNET_DEMO_PATH_M of the Intel path and its first three sensors. The replays publish
// only what the live robot_node and fusion_server received (odometry, the robot's scans,
// the sensors' scans, maps and motion); robot_node's FastSLAM (the demo's choice,
// deploy/lib/topology.sh says why) runs on the recorded stamps, so its map, and the
// estimates on it, depend on the samples, not on the pace.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "sensornet/dds/participant.hpp"
#include "sensornet/fusion/fusion_state_store.hpp"
#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mcap/reader.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;
constexpr int kSensors = 2;
// The first 110 m map both sensors' surroundings (the live demo locks them within ~60 m).
const char* kPathMetres = "110";
// The first two sensors of the demo's list (deploy/lib/topology.sh), as it places them.
const std::map<std::string, Pose2D> kTruth = {{"s-corridor", {5.22, -18.23, -2.53}},
                                              {"w-room-m", {-9.18, -12.97, -1.75}}};
// Between the replays: every one gets every recorded sample, robot_node publishes its maps
// on the scans' clock (the map after the first scan past each second) and fusion_server
// registers on each map as it comes, with the scans' median as of the map's stamp
// (ScanMedian::points(up_to)), so the pace hardly shows. What is left is which local map
// of the sensor's had come when a robot map did: the global search starts from it. Two
// runs of 2026-12-24 measured 0.0-0.5 mm and 0.000 deg apart; a CI run of 2026-12-25
// (before the median was taken as of the map) 0.256 deg apart, w-room-m's ICP ending
// in one of two nearby minima; one run after it 1.1 mm and 0.012 deg. The bound stays
// under half the robot map's 5 cm cell, and 0.5 deg.
// Before maps came on the scans' clock, a 10x replay had one map for the live run's ten,
// and one CI run saw w-room-m miss the few maps on which it registers (it scores 0.50-0.65
// against the gate's 0.6 as the map grows) and stay unlocked.
constexpr double kPaceTolerance = 0.02;  // m
constexpr double kPaceHeadingTolerance = 0.5 * kDeg;
// Between a replay and the live run: measured 0.0-2.5 mm, <= 0.14 deg over the two runs
// above (0.0-13.2 mm, <= 0.26 deg before; before the simulated robot's discovery grace, a
// live robot_node could miss the first odometry and end 48-169 mm away).
constexpr double kReplayTolerance = 0.05;  // m
constexpr double kReplayHeadingTolerance = 0.5 * kDeg;
// The global maps, cell by cell (free or occupied where both know the cell), and the known
// areas' ratio: measured 99.84-99.91 % and 0.999-1.001 over six runs (96.0 % against a live
// map that had missed the first odometry).
constexpr double kMapAgreement = 0.99;
constexpr double kKnownAreaTolerance = 0.02;
// The live run against the truth (the demo's spread: 25-194 mm, docs/benchmarks.md).
constexpr double kLiveTolerance = 0.30;

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

std::map<std::string, fusion::FusionCore::Persisted> estimates(const fs::path& state) {
  std::map<std::string, fusion::FusionCore::Persisted> out;
  for (auto& p : fusion::load_state(state).sensors) out[p.id] = p;
  return out;
}

std::string dds_line(const std::string& vendor, uint32_t domain) {
  return "dds: {vendor: " + vendor + ", domain: " + std::to_string(domain) + ", loopback: true}\n";
}

std::map<std::string, uint64_t> counters(const NodeStatus& s) {
  std::map<std::string, uint64_t> c;
  for (const auto& kv : s.counters) c[kv.name] = kv.value;
  return c;
}

class DemoReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("sensornet-demo-replay-" + std::to_string(live_domain_->id())));
    fs::remove_all(*dir_);
    testing::ChildProcess demo({"/usr/bin/env",
                                "SENSORNET_DOMAIN=" + std::to_string(live_domain_->id()),
                                "SENSORNET_DEMO_SENSORS=" + std::to_string(kSensors),
                                std::string("SENSORNET_DEMO_PATH_M=") + kPathMetres,
                                "SENSORNET_DEMO_OUT=" + (*dir_ / "live").string(),
                                "SENSORNET_BRIDGE_PORT=0",       // any free one: no clash
                                "SENSORNET_DEMO_PAGE_CHECK=on",  // the page, in Chromium, live
                                SENSORNET_DEMO_SH, SENSORNET_BUILD_DIR});
    *demo_output_ = demo.read_all();
    demo_status_ = demo.wait();
  }
  static void TearDownTestSuite() {
    // Kept when something failed: the logs and the recording say why.
    if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(*dir_);
    delete dir_;
  }

  // Replays the live recording into a fresh robot_node (Cyclone) and fusion_server (Fast
  // DDS) at `speed_args`; returns fusion_server's final state.
  std::map<std::string, fusion::FusionCore::Persisted> replay(const std::string& name,
                                                              std::vector<std::string> speed) {
    const testing::DomainLease domain;
    const fs::path d = *dir_ / name;
    fs::create_directories(d);
    std::ofstream(d / "fusion.yaml")
        << "log_level: info\nserver: {robot_id: robot, state_dir: " << (d / "state").string()
        << ", output_dir: " << (d / "map").string() << "}\n"
        << dds_line("fastdds", domain.id());
    // The live demo's robot_node, on this replay's domain (deploy/lib/topology.sh).
    std::ofstream(d / "robot.yaml")
        << "log_level: warn\n"
        << dds_line("cyclonedds", domain.id()) << "backend: {enabled: false}\n";
    dds::ParticipantOptions po;
    po.domain_id = domain.id();
    po.transport = dds::TransportOptions::loopback();
    dds::Participant participant(po);
    auto status = participant.create_reader(topics::kStatus, {.queue_capacity = 1000});

    // Logs to files: an undrained pipe would stall a chatty child.
    auto logged = [&d](const std::string& log, std::vector<std::string> argv) {
      std::string cmd = "exec";
      for (const auto& a : argv) cmd += " '" + a + "'";
      return std::vector<std::string>{"/bin/sh", "-c",
                                      cmd + " > '" + (d / log).string() + "' 2>&1"};
    };
    testing::ChildProcess fusion(logged(
        "fusion_server.log", {SENSORNET_FUSION_SERVER, "--config", (d / "fusion.yaml").string()}));
    testing::ChildProcess robot(
        logged("robot_node.log", {SENSORNET_ROBOT_NODE, "--config", (d / "robot.yaml").string()}));
    std::vector<std::string> argv = {SENSORNET_REPLAY, (*dir_ / "live" / "recording.mcap").string(),
                                     "--dds", "cyclonedds", "--domain", std::to_string(domain.id()),
                                     "--loopback", "-t", "sensornet/robot/odom", "-t",
                                     "sensornet/robot/scan", "-t", "sensornet/sensor/*",
                                     // odom, robot scan, sensor scan, local map (the demo's
                                     // sensors see no motion: the robot never enters their view)
                                     "--wait-for-readers", "4", "--wait-timeout", "60", "--quiet"};
    argv.insert(argv.end(), speed.begin(), speed.end());
    testing::ChildProcess replayer(logged("replay.log", argv));
    EXPECT_EQ(replayer.wait(), 0) << "see " << (d / "replay.log");
    // robot_node may lag a fast replay (it holds the backlog, losing nothing): it is done when
    // its status accounts for every recorded scan (processed, given up or pending) and no more
    // than the last is pending (no odometry will come to cover it).
    const uint64_t robot_scans = recorded_count("sensornet/robot/scan");
    uint64_t robot_maps = 0, fusion_maps = 0, robot_seen = 0, dropped = 0, pending = 0;
    // The robot map topic keeps the newest sample only: a fusion_server busy registering may
    // skip maps of a fast replay, but must end with the robot's last one (its stamp).
    uint64_t robot_map_stamp = 0, fusion_map_stamp = 0;
    const auto deadline = std::chrono::steady_clock::now() + 300s;
    auto take_status = [&] {
      status.wait(1s);
      for (const auto& s : status.take()) {
        auto c = counters(s.data);
        if (s.data.role == "robot") {
          robot_maps = std::max(robot_maps, c["maps_published"]);
          robot_map_stamp = std::max(robot_map_stamp, c["map_stamp_ms"]);
          robot_seen = std::max(robot_seen, c["scans"] + c["scans_dropped"]);
          pending = c["scans_pending"];
          dropped = std::max(dropped, c["scans_dropped"]);
        }
        if (s.data.role == "fusion") {
          fusion_maps = std::max(fusion_maps, c["robot_maps"]);
          fusion_map_stamp = std::max(fusion_map_stamp, c["robot_map_stamp_ms"]);
        }
      }
    };
    while (!(robot_seen + pending == robot_scans && pending <= 1) &&
           std::chrono::steady_clock::now() < deadline)
      take_status();
    EXPECT_EQ(robot_seen + pending, robot_scans) << "robot_node did not get every recorded scan";
    EXPECT_LE(pending, 1U);
    EXPECT_EQ(dropped, 0U) << "robot_node gave up scans";
    robot.terminate();  // publishes its last map on the way out
    EXPECT_EQ(robot.wait(), 0);
    // fusion_server has taken in robot_node's last map once the newest stamp it took is the
    // last one the robot sent (the robot's final status, sent on the way out, has it).
    take_status();
    while ((robot_map_stamp == 0 || fusion_map_stamp < robot_map_stamp) &&
           std::chrono::steady_clock::now() < deadline)
      take_status();
    EXPECT_GT(robot_map_stamp, 0U) << "robot_node's status never named a map";
    EXPECT_EQ(fusion_map_stamp, robot_map_stamp) << "fusion_server never saw robot_node's last map";
    // The core registers on map growth: give it its triggers before the final step.
    uint64_t locked = 0;
    while (locked < kTruth.size() && std::chrono::steady_clock::now() < deadline) {
      status.wait(1s);
      for (const auto& s : status.take())
        if (s.data.role == "fusion") locked = counters(s.data)["locked"];
    }
    std::printf("%s: robot_node %llu scans, %llu maps; fusion_server %llu robot maps\n",
                name.c_str(), static_cast<unsigned long long>(robot_seen),
                static_cast<unsigned long long>(robot_maps),
                static_cast<unsigned long long>(fusion_maps));
    fusion.terminate();
    EXPECT_EQ(fusion.wait(), 0);
    return estimates(d / "state");
  }

  // The share of the cells both global maps know (free or occupied) on which they agree,
  // and the ratio of their known areas. Cells are matched by world position.
  struct MapAgreement {
    double agree = 0.0;
    double known_ratio = 0.0;
  };
  static MapAgreement compare_global_maps(const fs::path& a_yaml, const fs::path& b_yaml) {
    const OccupancyGrid a = mapping::load_map(a_yaml);
    const OccupancyGrid b = mapping::load_map(b_yaml);
    auto occupied = [](int8_t v) { return v >= 65; };
    uint64_t both = 0, same = 0, known_a = 0, known_b = 0;
    for (int8_t v : b.data) known_b += v >= 0;
    for (uint32_t y = 0; y < a.height; ++y) {
      for (uint32_t x = 0; x < a.width; ++x) {
        const int8_t va = a.data[std::size_t{y} * a.width + x];
        if (va < 0) continue;
        ++known_a;
        const double wx = a.origin.x + (x + 0.5) * a.resolution;
        const double wy = a.origin.y + (y + 0.5) * a.resolution;
        const auto bx = static_cast<int64_t>(std::floor((wx - b.origin.x) / b.resolution));
        const auto by = static_cast<int64_t>(std::floor((wy - b.origin.y) / b.resolution));
        if (bx < 0 || by < 0 || bx >= b.width || by >= b.height) continue;
        const int8_t vb =
            b.data[static_cast<std::size_t>(by) * b.width + static_cast<std::size_t>(bx)];
        if (vb < 0) continue;
        ++both;
        same += occupied(va) == occupied(vb);
      }
    }
    return {both ? static_cast<double>(same) / static_cast<double>(both) : 0.0,
            known_a ? static_cast<double>(known_b) / static_cast<double>(known_a) : 0.0};
  }

  static uint64_t recorded_count(const std::string& topic) {
    const mcap::Reader reader(*dir_ / "live" / "recording.mcap");
    for (const auto& [id, ch] : reader.channels())
      if (ch.topic == topic && reader.statistics().channel_message_counts.count(id))
        return reader.statistics().channel_message_counts.at(id);
    return 0;
  }

  void expect_like_live(const std::map<std::string, fusion::FusionCore::Persisted>& got,
                        const std::string& what) {
    // The live view was up (the bridge listening, its address given) and stopped cleanly.
    EXPECT_NE(demo_output_->find("Foxglove WebSocket -> ws://127.0.0.1:"), std::string::npos)
        << *demo_output_;
    const auto live = estimates(*dir_ / "live" / "state");
    for (const auto& [id, truth] : kTruth) {
      ASSERT_TRUE(got.count(id)) << what << ": no estimate of " << id;
      const auto& g = got.at(id);
      const auto& l = live.at(id);
      EXPECT_EQ(g.state, RegistrationState::kLocked) << what << ": " << id;
      const double d =
          std::hypot(g.estimate.pose.x - l.estimate.pose.x, g.estimate.pose.y - l.estimate.pose.y);
      EXPECT_LE(d, kReplayTolerance)
          << what << ": " << id << " is " << 1e3 * d << " mm from the live run's estimate";
      EXPECT_LE(std::abs(wrap(g.estimate.pose.theta - l.estimate.pose.theta)),
                kReplayHeadingTolerance)
          << what << ": " << id;
      std::printf("%s: %s %.1f mm from live, %.3f deg\n", what.c_str(), id.c_str(), 1e3 * d,
                  std::abs(wrap(g.estimate.pose.theta - l.estimate.pose.theta)) / kDeg);
    }
    // The global map: the replay's against the live run's, cell by cell.
    const auto m = compare_global_maps(*dir_ / "live" / "map" / "global.yaml",
                                       *dir_ / ("replay-" + what) / "map" / "global.yaml");
    std::printf(
        "%s: global map agrees with live on %.2f %% of the cells both know; known "
        "area %.3f of live's\n",
        what.c_str(), 100.0 * m.agree, m.known_ratio);
    EXPECT_GE(m.agree, kMapAgreement) << what;
    EXPECT_NEAR(m.known_ratio, 1.0, kKnownAreaTolerance) << what;
  }

  static inline testing::DomainLease* live_domain_ = new testing::DomainLease();
  static inline fs::path* dir_ = nullptr;
  static inline std::string* demo_output_ = new std::string();
  static inline int demo_status_ = -1;
};

TEST_F(DemoReplay, TheLiveDemoLocksEverySensorAndRecordsEveryTopic) {
  ASSERT_EQ(demo_status_, 0) << *demo_output_;
  EXPECT_NE(demo_output_->find("recording: " + (*dir_ / "live" / "recording.mcap").string()),
            std::string::npos)
      << *demo_output_;
  const auto live = estimates(*dir_ / "live" / "state");
  for (const auto& [id, truth] : kTruth) {
    ASSERT_TRUE(live.count(id)) << id;
    EXPECT_EQ(live.at(id).state, RegistrationState::kLocked) << id;
    const auto& p = live.at(id).estimate.pose;
    EXPECT_LE(std::hypot(p.x - truth.x, p.y - truth.y), kLiveTolerance) << id;
  }
  // Every topic the system has, but the global map only when fusion_server made one, is in
  // the recording, with its QoS.
  mcap::Reader reader(*dir_ / "live" / "recording.mcap");
  std::map<std::string, uint64_t> counts;
  for (const auto& [id, ch] : reader.channels()) {
    counts[ch.topic] = reader.statistics().channel_message_counts.count(id)
                           ? reader.statistics().channel_message_counts.at(id)
                           : 0;
    // The DDS topics carry their QoS; the visualisation channels (docs/foxglove.md) are none.
    if (ch.topic.rfind("sensornet/", 0) == 0) {
      EXPECT_TRUE(ch.metadata.count("reliability")) << ch.topic;
    }
  }
  for (const char* t : {"sensornet/robot/odom", "sensornet/robot/scan", "sensornet/sensor/scan",
                        "sensornet/sensor/local_map", "sensornet/robot/map",
                        "sensornet/fusion/sensor_pose", "sensornet/status"}) {
    EXPECT_GT(counts[t], 0U) << t;
  }
}

// Issue 14: the demo's recording opens in Foxglove. The recorder wrote the visualisation
// channels beside the raw ones (--viz): each decodes with the npm packages Foxglove itself
// uses and holds what the raw message beside it holds (tests/viz/js/check_viz.cjs).
TEST_F(DemoReplay, TheRecordingOpensInFoxgloveWithEverythingDrawn) {
  ASSERT_EQ(demo_status_, 0) << *demo_output_;
  const fs::path recording = *dir_ / "live" / "recording.mcap";
  mcap::Reader r(recording);
  std::map<std::string, std::string> drawn;  // topic -> schema
  for (const auto& [id, ch] : r.channels()) {
    const auto& schema = r.schemas().at(ch.schema_id);
    if (schema.encoding == "ros2msg") drawn[ch.topic] = schema.name;
  }
  for (const char* t :
       {"/map", "/robot/map", "/robot/scan", "/robot/path", "/tf", "/tf_static", "/sensors/scene",
        "/sensors/s-corridor/pose", "/sensors/s-corridor/scan", "/sensors/s-corridor/local_map"}) {
    EXPECT_TRUE(drawn.count(t)) << t;
  }
  testing::ChildProcess check(
      {"/usr/bin/env", "node", SENSORNET_CHECK_VIZ_JS, SENSORNET_NPM_DIR, recording.string()},
      {.stderr_to_stdout = true});
  const std::string out = check.read_all();
  const int rc = check.wait();
  if (rc == 77 || rc == 127) GTEST_SKIP() << "node or the npm packages are missing: " << out;
  EXPECT_EQ(rc, 0) << out;
}

// The bridge's browser page, loaded in headless Chromium while the demo ran
// (tests/bridge/js/page_check.cjs, started by demo.sh): it drew the map and the robot and
// listed fusion_server and every sensor. (BridgePage.* checks its pixels against known walls.)
TEST_F(DemoReplay, TheLivePageDrewTheMapAndTheRobotAndListedEveryNode) {
  const std::string marker = "demo: page check: exit ";
  const auto at = demo_output_->find(marker);
  ASSERT_NE(at, std::string::npos) << *demo_output_;
  const std::string line = demo_output_->substr(at, demo_output_->find('\n', at) - at);
  if (line.rfind(marker + "77", 0) == 0 || line.rfind(marker + "127", 0) == 0)
    GTEST_SKIP() << "node, playwright-core or chromium missing: " << line;
  std::ifstream log(*dir_ / "live" / "logs" / "page_check.log");
  const std::string checked((std::istreambuf_iterator<char>(log)), {});
  EXPECT_EQ(line.rfind(marker + "0:", 0), 0U) << line << "\n" << checked;
  EXPECT_NE(line.find(" 0 failed"), std::string::npos) << line;
  EXPECT_TRUE(fs::exists(*dir_ / "live" / "page.png"));
}

TEST_F(DemoReplay, ReplaysAtTenTimesAsFastAsPossibleAndOnceGiveTheLiveEstimates) {
  ASSERT_EQ(demo_status_, 0) << *demo_output_;
  const auto fast = replay("replay-10x", {"--speed", "10"});
  expect_like_live(fast, "10x");
  const auto max = replay("replay-max", {"--max"});
  expect_like_live(max, "max");
  const auto once = replay("replay-1x", {"--speed", "1"});
  expect_like_live(once, "1x");
  // The pace does not change the result.
  for (const auto* other : {&max, &once}) {
    for (const auto& [id, truth] : kTruth) {
      const auto& a = fast.at(id).estimate.pose;
      const auto& b = other->at(id).estimate.pose;
      EXPECT_LE(std::hypot(a.x - b.x, a.y - b.y), kPaceTolerance) << id;
      EXPECT_LE(std::abs(wrap(a.theta - b.theta)), kPaceHeadingTolerance) << id;
    }
  }
}

}  // namespace
}  // namespace sensornet

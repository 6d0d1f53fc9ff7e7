// robot_node over a recording. The ctest fixtures (the chain is described in
// tests/CMakeLists.txt) record the rooms loop with sensornet-scenario --record (no DDS: the
// same bytes on every run) and run `robot_node --input` over it twice, into robot_a and
// robot_b. Here: both runs wrote the same bytes, and so do runs with other thread counts; the
// path is the robot's true path within what FastSLAM manages (measured 38.5 mm RMS, 73.5 mm
// worst, as in the scenario runner); robot.mcap holds what the live node would have
// published, on the recording's clock and at the live rates; no DDS participant is made;
// damaged inputs are read as far as they are whole, named with the file and the offset, undecodable
// payloads are counted and named, a topic of the wrong type is an error naming it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "offline_files.hpp"
#include "recording_edit.hpp"
#include "sensornet/dds/topics.hpp"
#include "sensornet/recording/recording_reader.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/scenario/scenario_spec.hpp"

namespace sensornet {
namespace {

namespace fs = std::filesystem;
using testing::run;

const fs::path kDir = SENSORNET_OFFLINE_DIR;
const fs::path kRecording = kDir / "rooms.mcap";
const std::string kRobotNode = SENSORNET_ROBOT_NODE;
const fs::path kRooms = fs::path(SENSORNET_SCENARIO_DIR) / "rooms-loop.yaml";

// A scratch directory of this test, emptied first.
fs::path scratch(const std::string& name) {
  const fs::path d = kDir / "robot_node_test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string robot_node(const std::vector<fs::path>& inputs, const fs::path& out,
                       const std::string& extra = "") {
  std::string cmd = "'" + kRobotNode + "'";
  for (const auto& i : inputs) cmd += " --input '" + i.string() + "'";
  return cmd + " --out '" + out.string() + "' --quiet " + extra;
}

// The first file that differs (or is missing on one side); empty when the trees are equal.
std::string first_difference(const fs::path& a, const fs::path& b) {
  const auto fa = testing::files_under(a);
  const auto fb = testing::files_under(b);
  if (fa != fb) return "the file lists differ";
  for (const std::string& f : fa) {
    if (testing::read_bytes(a / f) != testing::read_bytes(b / f)) return f;
  }
  return "";
}

nlohmann::json stats_of(const fs::path& dir) {
  return nlohmann::json::parse(testing::read_bytes(dir / "stats.json"));
}

TEST(RobotNodeOffline, TwoRunsWriteTheSameBytes) {
  const auto files = testing::files_under(kDir / "robot_a");
  // The back end (on by default) adds its pose graph.
  EXPECT_EQ(files, (std::vector<std::string>{"graph.g2o", "map.pgm", "map.png", "map.yaml",
                                             "robot.mcap", "stats.json", "trajectory.txt"}));
  EXPECT_EQ(first_difference(kDir / "robot_a", kDir / "robot_b"), "");
}

TEST(RobotNodeOffline, TheThreadCountDoesNotChangeABit) {
  // FastSLAM updates each particle on whichever worker is free, from its own random stream
  // (seed, step, particle): the result must not depend on how many workers there are. The
  // back end (the default, robot_a) runs no particle filter; FastSLAM alone is
  // `--backend off`.
  for (const char* threads : {"1", "3"}) {
    const fs::path out = scratch(std::string("threads") + threads);
    const auto r =
        run(robot_node({kRecording}, out, std::string("--threads ") + threads), out / "stderr.txt");
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    fs::remove(out / "stderr.txt");
    EXPECT_EQ(first_difference(kDir / "robot_a", out), "") << threads << " threads";
  }
  std::vector<fs::path> front_end;
  for (const char* threads : {"1", "3"}) {
    const fs::path out = scratch(std::string("front_end_threads") + threads);
    const auto r =
        run(robot_node({kRecording}, out, std::string("--backend off --threads ") + threads),
            out / "stderr.txt");
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    fs::remove(out / "stderr.txt");
    front_end.push_back(out);
  }
  EXPECT_EQ(first_difference(front_end[0], front_end[1]), "") << "FastSLAM, 1 and 3 threads";
}

TEST(RobotNodeOffline, FollowsTheTruePath) {
  // The world frame is the map frame: the simulated odometry starts at the true pose.
  const scenario::ScenarioSpec spec = scenario::load_scenario(kRooms);
  const robot_sim::SimulatedRobot truth(scenario::robot_options(spec, scenario::build_world(spec)));
  std::ifstream traj(kDir / "robot_a" / "trajectory.txt");
  double t = 0.0, x = 0.0, y = 0.0, theta = 0.0, sum2 = 0.0, worst = 0.0;
  std::size_t n = 0;
  while (traj >> t >> x >> y >> theta) {
    const Pose2D p = truth.true_pose_at(Time::from_seconds(t));
    const double e = std::hypot(x - p.x, y - p.y);
    sum2 += e * e;
    worst = std::max(worst, e);
    ++n;
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(n));
  std::printf("%zu poses, position error %.1f mm RMS, %.1f mm worst\n", n, 1e3 * rms, 1e3 * worst);
  // One pose per scan: 10 Hz over the 61.45 s of the loop, every one placed.
  EXPECT_EQ(n, 615U);
  EXPECT_EQ(stats_of(kDir / "robot_a")["scans"], 615);
  EXPECT_EQ(stats_of(kDir / "robot_a")["scans_dropped"], 0);
  EXPECT_LE(rms, 0.05);
  EXPECT_LE(worst, 0.1);
}

TEST(RobotNodeOffline, PublishesWhatTheLiveNodeWouldOnTheRecordingClock) {
  recording::RecordingReader reader({kDir / "robot_a" / "robot.mcap"});
  recording::RecordingReader input({kRecording});
  std::map<std::string, std::vector<uint64_t>> times;
  std::optional<Trajectory> last_path;
  std::optional<NodeStatus> last_status;
  std::optional<RobotGraph> last_graph;
  const std::string graph_topic(topics::kRobotGraph.name), submap_topic(topics::kRobotSubmap.name);
  std::set<std::string> submap_ids;
  bool stamps_are_log_times = true;
  reader.play({}, [&](const recording::RecordedMessage& m) {
    times[m.channel->topic].push_back(m.log_time_ns);
    // The graph and the pose are stamped with their last scan's time, as live.
    if (m.channel->topic != graph_topic && m.channel->topic != topics::kRobotPose.name) {
      std::visit(
          [&](const auto& msg) {
            stamps_are_log_times &=
                msg.header.stamp.nanoseconds() == static_cast<int64_t>(m.log_time_ns);
          },
          m.message);
    }
    if (const auto* p = std::get_if<Trajectory>(&m.message)) last_path = *p;
    if (const auto* s = std::get_if<NodeStatus>(&m.message)) last_status = *s;
    if (const auto* g = std::get_if<RobotGraph>(&m.message)) last_graph = *g;
    if (m.channel->topic == submap_topic)
      submap_ids.insert(std::get<OccupancyGrid>(m.message).map_id);
    return true;
  });
  EXPECT_TRUE(stamps_are_log_times);
  // With the back end (robot.yaml's default) its graph and each finished submap once, the
  // last graph naming every one of them, forced out at the end.
  ASSERT_EQ(times.size(), 6U);
  ASSERT_TRUE(last_graph.has_value());
  EXPECT_EQ(times.at(graph_topic).back(), input.end_time_ns());
  EXPECT_EQ(submap_ids.size(), times.at(submap_topic).size()) << "a submap sent twice";
  ASSERT_EQ(last_graph->submap_nodes.size(), submap_ids.size());
  for (const uint32_t n : last_graph->submap_nodes)
    EXPECT_EQ(submap_ids.count("robot/submap/" + std::to_string(n)), 1U) << n;
  times.erase(graph_topic);
  times.erase(submap_topic);
  // The live periods (deploy/config/robot.yaml defaults), in recording time; the last
  // message of each topic is the one forced out at the end.
  const std::map<std::string, double> period = {{std::string(topics::kRobotPose.name), 0.1},
                                                {std::string(topics::kRobotTrajectory.name), 1.0},
                                                {std::string(topics::kRobotMap.name), 1.0},
                                                {std::string(topics::kStatus.name), 1.0}};
  for (const auto& [topic, t] : times) {
    ASSERT_GT(t.size(), 10U) << topic;
    EXPECT_GE(t.front(), input.start_time_ns()) << topic;
    EXPECT_EQ(t.back(), input.end_time_ns()) << topic;
    uint64_t shortest = UINT64_MAX;
    for (std::size_t i = 1; i + 1 < t.size(); ++i) shortest = std::min(shortest, t[i] - t[i - 1]);
    EXPECT_GE(static_cast<double>(shortest) * 1e-9, period.at(topic) - 1e-9) << topic;
    // ... and not much longer: odometry comes at 50 Hz, so something is due within 20 ms.
    EXPECT_NEAR(
        static_cast<double>(t.back() - t.front()) * 1e-9 / static_cast<double>(t.size() - 1),
        period.at(topic), 0.1 * period.at(topic) + 0.02)
        << topic;
  }
  // The last path is the trajectory file's, pose for pose.
  ASSERT_TRUE(last_path.has_value());
  std::ifstream traj(kDir / "robot_a" / "trajectory.txt");
  std::string line;
  std::size_t k = 0;
  while (std::getline(traj, line)) {
    ASSERT_LT(k, last_path->poses.size());
    const TimedPose2D& p = last_path->poses[k++];
    char expect[128];
    std::snprintf(expect, sizeof expect, "%.6f %.7f %.7f %.7f", p.stamp.seconds(), p.pose.x,
                  p.pose.y, p.pose.theta);
    EXPECT_EQ(line, expect) << "pose " << k;
  }
  EXPECT_EQ(k, last_path->poses.size());
  ASSERT_TRUE(last_status.has_value());
  EXPECT_EQ(last_status->node_id, "robot_node/robot");
  EXPECT_EQ(last_status->vendor, "offline");
  std::map<std::string, uint64_t> counters;
  for (const Counter& c : last_status->counters) counters[c.name] = c.value;
  EXPECT_EQ(counters["scans"], 615U);
  EXPECT_EQ(counters["maps_published"], times[std::string(topics::kRobotMap.name)].size());
}

TEST(RobotNodeOffline, MakesNoDdsParticipant) {
  // Under the shim an IP socket (every DDS participant opens some) aborts the process.
  const fs::path dir = scratch("no_network");
  const std::string preload = "LD_PRELOAD='" + std::string(SENSORNET_NO_NETWORK) + "' ";
  const auto offline = run(preload + robot_node({kRecording}, dir / "out"), dir / "offline.txt");
  EXPECT_EQ(offline.exit_code, 0) << offline.stderr_text;
  EXPECT_EQ(first_difference(kDir / "robot_a", dir / "out"), "");
  // The shim does catch a participant: it stops the live node at once.
  std::ofstream(dir / "live.yaml") << "log_level: warn\ndds: {domain: 231, loopback: true}\n";
  const auto live = run(
      preload + "timeout 30 '" + kRobotNode + "' --config '" + (dir / "live.yaml").string() + "'",
      dir / "live.txt");
  EXPECT_NE(live.exit_code, 0);
  EXPECT_NE(live.stderr_text.find("no_network: an IP socket"), std::string::npos)
      << live.stderr_text;
}

// Issue 17: a recording without its ending (a recorder killed) or with a damaged chunk is
// read all the same, with one warning naming the file, the offset and what was read.
TEST(RobotNodeOffline, ATruncatedRecordingIsScannedWithANoticeNamingTheFileAndTheOffset) {
  const fs::path dir = scratch("truncated");
  const std::string bytes = testing::read_bytes(kRecording);
  std::ofstream(dir / "cut.mcap", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const auto r = run(robot_node({dir / "cut.mcap"}, dir / "out"), dir / "stderr.txt");
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string where = "cut.mcap: offset " + std::to_string(bytes.size() / 2) + ": no footer";
  EXPECT_NE(r.stderr_text.find(where), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("; scanned"), std::string::npos) << r.stderr_text;
  const auto stats = stats_of(dir / "out");
  EXPECT_EQ(stats["scanned_files"], 1);
  EXPECT_NE(r.stderr_text.find(" " + std::to_string(stats["messages"].get<uint64_t>()) +
                               " messages read"),
            std::string::npos)
      << r.stderr_text;
}

TEST(RobotNodeOffline, ADamagedChunkIsSkippedAndNamedWithTheFileAndTheOffset) {
  const fs::path dir = scratch("damaged");
  std::string bytes = testing::read_bytes(kRecording);
  for (std::size_t i = 0; i < 4; ++i) bytes[bytes.size() / 3 + i] ^= '\x5a';
  std::ofstream(dir / "bad.mcap", std::ios::binary) << bytes;
  const auto r = run(robot_node({dir / "bad.mcap"}, dir / "out"), dir / "stderr.txt");
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("bad.mcap: 1 damaged chunk skipped (offset "), std::string::npos)
      << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("Chunk"), std::string::npos) << r.stderr_text;
  const auto stats = stats_of(dir / "out");
  EXPECT_EQ(stats["damaged_chunks"], 1);
  EXPECT_EQ(stats["scanned_files"], 0);
}

TEST(RobotNodeOffline, AnUndecodablePayloadIsCountedAndNamedNotFatal) {
  const fs::path dir = scratch("undecodable");
  uint64_t odometry = 0;
  testing::copy_recording(
      kRecording, dir / "garbled.mcap",
      [&](recording::RecordingWriter& w, const mcap::Message& m, const std::string& topic) {
        if (topic != topics::kRobotOdometry.name || ++odometry != 100) return;
        const std::vector<uint8_t> junk = {0x00, 0x01, 0x00, 0x00, 0xde, 0xad};
        w.write_payload(topic, dds::TypeId::kOdometry, topics::kRobotOdometry.qos, junk, m.log_time,
                        m.publish_time);
      });
  const auto r = run(robot_node({dir / "garbled.mcap"}, dir / "out"), dir / "stderr.txt");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("1 undecodable message(s) skipped"), std::string::npos)
      << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("garbled.mcap: sensornet/robot/odom at log time"), std::string::npos)
      << r.stderr_text;
  const nlohmann::json stats = stats_of(dir / "out");
  EXPECT_EQ(stats["undecodable_messages"], 1);
  EXPECT_EQ(stats["messages"], stats_of(kDir / "robot_a")["messages"]);
  EXPECT_EQ(stats["scans"], 615);
}

// Issue 17: a 0.4 s odometry glitch to x = 10 km in a recording exhausted memory
// (std::bad_alloc after 29 s), x = 1e12 left the pose stuck there, NaN gave NaN poses. The
// hostile samples, slipped in between the recorded ones, are each rejected and counted, and
// the run maps the loop exactly as without them.
TEST(RobotNodeOffline, GlitchingOdometryInARecordingIsRejectedAndTheRunIsAsWithoutIt) {
  const fs::path dir = scratch("odometry_glitch");
  uint64_t odometry = 0, glitches = 0;
  testing::copy_recording(
      kRecording, dir / "glitch.mcap",
      [&](recording::RecordingWriter& w, const mcap::Message& m, const std::string& topic) {
        if (topic != topics::kRobotOdometry.name) return;
        ++odometry;
        if (odometry < 200 || odometry >= 240) return;
        Odometry o = cdr::decode<Odometry>(m.data);
        o.header.stamp = Time::from_nanoseconds(o.header.stamp.nanoseconds() + 1'000'000);
        if (odometry < 220) {
          o.pose.pose.x = 10000.0;  // the glitch
        } else if (odometry < 230) {
          o.pose.pose.x = 1e12;
        } else {
          o.pose.pose.y = std::nan("");
        }
        ++glitches;
        w.write_payload(topic, dds::TypeId::kOdometry, topics::kRobotOdometry.qos, cdr::encode(o),
                        m.log_time + 1'000'000, m.publish_time + 1'000'000);
      });
  ASSERT_EQ(glitches, 40U);
  const auto r = run(robot_node({dir / "glitch.mcap"}, dir / "out"), dir / "stderr.txt");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("rejected odometry from 'robot'"), std::string::npos)
      << r.stderr_text;
  const nlohmann::json stats = stats_of(dir / "out");
  EXPECT_EQ(stats["rejected_inputs"], 40);
  EXPECT_EQ(stats["rejected"]["odometry.step"], 20);
  EXPECT_EQ(stats["rejected"]["odometry.pose"], 20);
  EXPECT_EQ(stats["odometry_resets"], 0);
  EXPECT_EQ(stats["scans"], 615);
  // The same path and map, byte for byte.
  for (const char* f : {"trajectory.txt", "map.pgm"}) {
    std::ifstream a(kDir / "robot_a" / f, std::ios::binary), b(dir / "out" / f, std::ios::binary);
    const std::string x((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
    const std::string y((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_TRUE(x == y) << f << " differs from the run without the glitches";
  }
}

TEST(RobotNodeOffline, ATopicOfTheWrongTypeIsAnErrorNamingIt) {
  const fs::path dir = scratch("wrong_type");
  {
    recording::RecordingWriter w(dir / "odd.mcap");
    LaserScan scan;
    scan.sensor_id = "robot";
    scan.ranges = {1.0F};
    const auto bytes = cdr::encode(scan);
    w.write_payload(topics::kRobotOdometry.name, dds::TypeId::kLaserScan,
                    topics::kRobotOdometry.qos, bytes, 1000, 1000);
    w.close();
  }
  const auto r = run(robot_node({dir / "odd.mcap"}, dir / "out"), dir / "stderr.txt");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.stderr_text.find("odd.mcap: topic 'sensornet/robot/odom' is recorded as "
                               "sensornet::msg::LaserScan; sensornet sends "
                               "sensornet::msg::Odometry on it"),
            std::string::npos)
      << r.stderr_text;
}

}  // namespace
}  // namespace sensornet

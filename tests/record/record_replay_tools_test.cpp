// sensornet-record and sensornet-replay over DDS, driven in-process on both vendors: what is
// recorded are the wire bytes with the topic's QoS; what is replayed arrives with the
// recorded content, latched samples before the start first, under remapped names.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>

#include "sensornet/mcap/reader.hpp"
#include "sensornet/messages/cdr.hpp"
#include "sensornet/record/recorder.hpp"
#include "sensornet/record/replayer.hpp"
#include "sensornet/recording/recording_format.hpp"
#include "sensornet/recording/recording_reader.hpp"
#include "sensornet/recording/recording_writer.hpp"
#include "sensornet/testing/fixtures.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "sensornet/viz/ros_messages.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const auto d =
      fs::temp_directory_path() / ("sensornet-record-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

dds::ParticipantOptions on(dds::Vendor v, uint32_t domain) {
  dds::ParticipantOptions o = testing::loopback_options(v, domain);
  return o;
}

Odometry odom(int i) {
  auto o = testing::make_fixture<Odometry>("robot");
  o.header.stamp = Time::from_seconds(100.0 + 0.1 * i);
  o.pose.pose.x = i;
  return o;
}

TEST(RecordingFormat, SchemasAreSelfContainedIdlAndQosRoundTrips) {
  for (const auto& t : recording::system_topics()) {
    const std::string text = recording::schema_text(t.type);
    EXPECT_EQ(text.find("#include"), std::string::npos) << t.name;
    EXPECT_NE(text.find("struct Header"), std::string::npos) << t.name;
    const std::string name = recording::schema_name(t.type);
    EXPECT_NE(text.find("struct " + name.substr(name.rfind(':') + 1)), std::string::npos);
    EXPECT_EQ(recording::type_from_schema_name(name), t.type);
    EXPECT_EQ(recording::qos_from_metadata(recording::qos_metadata(t.profile)),
              dds::qos_settings(t.profile))
        << t.name;
  }
  EXPECT_FALSE(recording::type_from_schema_name("geometry_msgs::msg::Pose"));
  auto m = recording::qos_metadata(dds::QosProfile::kStatus);
  m["durability"] = "persistent";
  try {
    (void)recording::qos_from_metadata(m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'durability': 'persistent'"), std::string::npos)
        << e.what();
  }
  m.erase("durability");
  EXPECT_THROW((void)recording::qos_from_metadata(m), std::invalid_argument);
}

TEST(RecordingFormat, TopicGlobs) {
  EXPECT_TRUE(recording::topic_matches("sensornet/sensor/*", "sensornet/sensor/scan"));
  EXPECT_TRUE(recording::topic_matches("*/scan", "sensornet/robot/scan"));
  EXPECT_TRUE(recording::topic_matches("sensornet/*/sc?n", "sensornet/robot/scan"));
  EXPECT_FALSE(recording::topic_matches("sensornet/sensor/*", "sensornet/robot/scan"));
  EXPECT_FALSE(recording::topic_matches("*/map", "sensornet/robot/map_old"));
  EXPECT_TRUE(recording::topic_matches("*", "anything/at/all"));
  const auto sel = record::select_topics({"sensornet/robot/*"}, {"*/pose", "*/trajectory"});
  std::vector<std::string> names;
  for (const auto& t : sel) names.push_back(t.name);
  EXPECT_EQ(names, (std::vector<std::string>{"sensornet/robot/odom", "sensornet/robot/scan",
                                             "sensornet/robot/map", "sensornet/robot/graph",
                                             "sensornet/robot/submap"}));
  EXPECT_THROW((void)record::select_topics({"sensornet/robto/*"}, {}), std::invalid_argument);
}

TEST(RecordingReader, MergesFilesInLogTimeOrderAndNamesWhatItCannotDecode) {
  const auto dir = temp_dir("merge");
  {
    recording::RecordingWriter a(dir / "a.mcap");
    recording::RecordingWriter b(dir / "b.mcap");
    for (int i = 0; i < 10; ++i) {
      (i % 2 ? a : b).write("sensornet/robot/odom", odom(i), 1000 + 10 * static_cast<uint64_t>(i));
    }
    // A payload cut short: counted and named, the rest still plays.
    auto bytes = cdr::encode(odom(99));
    bytes.resize(20);
    a.write_payload("sensornet/robot/odom", dds::TypeId::kOdometry,
                    dds::QosProfile::kReliableStream, bytes, 1005, 0);
  }
  recording::RecordingReader reader({dir / "a.mcap", dir / "b.mcap"});
  std::vector<double> xs;
  const auto stats = reader.play({}, [&](const recording::RecordedMessage& m) {
    xs.push_back(std::get<Odometry>(m.message).pose.pose.x);
    return true;
  });
  EXPECT_EQ(xs, (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(stats.undecodable, 1U);
  EXPECT_NE(stats.first_error.find("a.mcap: sensornet/robot/odom at log time 1005 ns: Odometry."),
            std::string::npos)
      << stats.first_error;
  EXPECT_EQ(reader.start_time_ns(), 1000U);
  EXPECT_EQ(reader.end_time_ns(), 1090U);
}

class RecordReplay : public ::testing::TestWithParam<dds::Vendor> {};

TEST_P(RecordReplay, RecordsWireBytesAndReplaysThemWithTheirQos) {
  const testing::DomainLease domain;
  const auto dir = temp_dir(std::string("rr-") + std::string(dds::to_string(GetParam())));
  const dds::Vendor other = dds::other(GetParam());
  constexpr int kOdometry = 50;
  const auto map1 =
      testing::make_fixture<OccupancyGrid>("s1", {.grid_width = 300, .grid_height = 200});
  auto map2 = map1;
  map2.data[0] = OccupancyGrid::kOccupied;
  map2.header.stamp = Time::from_seconds(200.0);
  const auto fixture_status = testing::make_fixture<NodeStatus>("s1");
  {
    // The publisher on one vendor, the recorder on the other.
    dds::Participant pub(on(GetParam(), domain.id()));
    dds::Participant rec(on(other, domain.id()));
    record::RecorderOptions ro;
    ro.output = dir / "run.mcap";
    ro.topics = {"sensornet/robot/odom", "sensornet/sensor/local_map"};
    ro.mcap.compression = mcap::Compression::kLz4;
    record::Recorder recorder(rec, ro);
    auto odometry = pub.create_writer(topics::kRobotOdometry);
    auto maps = pub.create_writer(topics::kSensorMap);
    auto status = pub.create_writer(topics::kStatus);  // not selected: never recorded
    ASSERT_TRUE(odometry.wait_for_matched(1, 20s));
    ASSERT_TRUE(maps.wait_for_matched(1, 20s));
    // Matched on the writers' side is not discovered on the reader's: a volatile sample sent
    // before the recorder knows its writer is lost to it.
    const auto until = std::chrono::steady_clock::now() + 20s;
    while (recorder.matched_writers() < 2 && std::chrono::steady_clock::now() < until)
      recorder.spin_once(20ms);
    ASSERT_EQ(recorder.matched_writers(), 2);
    maps.write(map1);
    // Keep-last 1 per key: map2 may replace an undelivered map1, as DDS allows.
    ASSERT_TRUE(maps.wait_for_acks(20s));
    for (int i = 0; i < kOdometry; ++i) odometry.write(odom(i));
    maps.write(map2);
    status.write(fixture_status);
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (recorder.messages() < kOdometry + 2 && std::chrono::steady_clock::now() < deadline)
      recorder.spin_once(50ms);
    EXPECT_EQ(recorder.messages(), kOdometry + 2U);
    EXPECT_EQ(recorder.dropped(), 0U);
    recorder.close();
  }
  // The file: lz4 chunks, two channels with their QoS, and each payload the exact CDR bytes.
  {
    mcap::Reader file(dir / "run.mcap");
    EXPECT_TRUE(file.indexed());
    ASSERT_EQ(file.channels().size(), 2U);
    for (const auto& ci : file.chunk_indexes()) EXPECT_EQ(ci.compression, "lz4");
    for (const auto& [id, ch] : file.channels()) {
      EXPECT_EQ(ch.message_encoding, "cdr");
      EXPECT_EQ(file.schemas().at(ch.schema_id).encoding, "omgidl");
      const auto* t = recording::find_system_topic(ch.topic);
      ASSERT_NE(t, nullptr);
      EXPECT_EQ(ch.metadata, recording::qos_metadata(t->profile));
    }
    int i = 0;
    for (const auto& m : file.read_messages({.topics = {"sensornet/robot/odom"}})) {
      EXPECT_EQ(m.data, cdr::encode(odom(i))) << "odometry " << i;
      EXPECT_EQ(m.sequence, static_cast<uint32_t>(i));
      // One clock, written after the recorder started: the source time is the log time.
      EXPECT_EQ(m.log_time, m.publish_time);
      ++i;
    }
    EXPECT_EQ(i, kOdometry);
    const auto ms = file.read_messages({.topics = {"sensornet/sensor/local_map"}});
    ASSERT_EQ(ms.size(), 2U);
    EXPECT_EQ(ms[1].data, cdr::encode(map2));
  }
  // Replay from after the first map: a reader joining late still gets the map the recording
  // held then (map1, latched), then the rest, under the remapped odometry name.
  {
    const testing::DomainLease replay_domain;
    dds::Participant player(on(other, replay_domain.id()));
    dds::Participant sub(on(GetParam(), replay_domain.id()));
    record::ReplayOptions po;
    po.files = {dir / "run.mcap"};
    po.speed = 0.0;
    po.progress_s = 0.0;
    po.remap = {{"sensornet/robot/odom", "replayed/odom"}};
    // The replayer's writers must see the readers too (discovery is not symmetric in time):
    // a volatile sample written before that is lost to them.
    po.wait_for_readers = 2;
    po.wait_timeout_s = 20.0;
    // Start just after the 25th odometry sample was received.
    mcap::Reader file(dir / "run.mcap");
    const auto odoms = file.read_messages({.topics = {"sensornet/robot/odom"}});
    po.start_s =
        static_cast<double>(odoms[25].log_time - file.statistics().message_start_time) * 1e-9;
    auto odo_reader = sub.create_reader<Odometry>(
        "replayed/odom", dds::qos_settings(dds::QosProfile::kReliableStream),
        {.queue_capacity = 1000});
    record::Replayer replayer(player, po);
    const std::atomic<bool> stop{false};
    // The late joiner: the map reader exists only once the replay has started... here it is
    // created before run() but after the writers, and gets the latched sample either way.
    auto map_reader = sub.create_reader(topics::kSensorMap);
    ASSERT_TRUE(odo_reader.wait_for_matched(1, 20s));
    ASSERT_TRUE(map_reader.wait_for_matched(1, 20s));
    const auto stats = replayer.run(stop);
    EXPECT_TRUE(replayer.wait_for_acks(10.0));
    EXPECT_EQ(stats.latched_at_start, 1U);
    std::vector<Odometry> got;
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (got.size() < 25 && std::chrono::steady_clock::now() < deadline) {
      odo_reader.wait(200ms);
      for (auto& s : odo_reader.take()) got.push_back(s.data);
    }
    // The 25th sample may sit at exactly the start time; the ones after it must all arrive.
    ASSERT_GE(got.size(), 24U);
    EXPECT_EQ(got.back(), odom(kOdometry - 1));
    for (std::size_t k = 1; k < got.size(); ++k)
      EXPECT_EQ(got[k].pose.pose.x, got[k - 1].pose.pose.x + 1.0);
    std::vector<OccupancyGrid> grids;
    while (grids.size() < 2 && std::chrono::steady_clock::now() < deadline) {
      map_reader.wait(200ms);
      for (auto& s : map_reader.take()) grids.push_back(s.data);
    }
    ASSERT_GE(grids.size(), 1U);
    EXPECT_EQ(grids.front(), map1);
    EXPECT_EQ(grids.back(), map2);
  }
  fs::remove_all(dir);
}

// A recording made when robot/odom was volatile (reliable-stream) still reaches a reader with
// today's QoS (reliable-history: transient local), which a volatile writer never matches: the
// replayer offers at least what today's readers of a system topic ask for.
TEST_P(RecordReplay, AnOldRecordingsWeakerQosIsRaisedToTodaysReaders) {
  const testing::DomainLease domain;
  const auto dir = temp_dir(std::string("oldqos-") + std::string(dds::to_string(GetParam())));
  {
    recording::RecordingWriter w(dir / "old.mcap");
    for (int i = 0; i < 10; ++i) {
      w.write_payload("sensornet/robot/odom", dds::TypeId::kOdometry,
                      dds::QosProfile::kReliableStream, cdr::encode(odom(i)),
                      1000 + 10 * static_cast<uint64_t>(i), 0);
    }
  }
  dds::Participant player(on(dds::other(GetParam()), domain.id()));
  dds::Participant sub(on(GetParam(), domain.id()));
  auto reader = sub.create_reader(topics::kRobotOdometry, {.queue_capacity = 100});
  record::ReplayOptions po;
  po.files = {dir / "old.mcap"};
  po.speed = 0.0;
  po.progress_s = 0.0;
  po.wait_for_readers = 1;
  po.wait_timeout_s = 20.0;
  record::Replayer replayer(player, po);
  ASSERT_TRUE(reader.wait_for_matched(1, 20s)) << "today's reader never matched the replay";
  const std::atomic<bool> stop{false};
  replayer.run(stop);
  EXPECT_TRUE(replayer.wait_for_acks(10.0));
  std::vector<double> xs;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (xs.size() < 10 && std::chrono::steady_clock::now() < deadline) {
    reader.wait(200ms);
    for (auto& s : reader.take()) xs.push_back(s.data.pose.pose.x);
  }
  EXPECT_EQ(xs, (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  fs::remove_all(dir);
}

// --viz (docs/foxglove.md): next to each raw sample, at its log time, the ROS 2 messages made
// from it, in ros2msg schemas; a reader of sensornet recordings passes them by.
TEST_P(RecordReplay, WithVizTheVisualisationChannelsSitBesideTheRawOnes) {
  const testing::DomainLease domain;
  const auto dir = temp_dir(std::string("viz-") + std::string(dds::to_string(GetParam())));
  auto map = testing::make_fixture<OccupancyGrid>("s1", {.grid_width = 40, .grid_height = 30});
  map.header.frame_id = "s1";
  SensorPoseEstimate locked;
  locked.header = {Time::from_seconds(50.0), "map"};
  locked.sensor_id = "s1";
  locked.state = RegistrationState::kLocked;
  locked.pose.pose = {2.0, -1.0, 0.4};
  {
    dds::Participant pub(on(GetParam(), domain.id()));
    dds::Participant rec(on(dds::other(GetParam()), domain.id()));
    record::RecorderOptions ro;
    ro.output = dir / "viz.mcap";
    ro.topics = {"sensornet/sensor/local_map", "sensornet/fusion/sensor_pose"};
    ro.viz = true;
    record::Recorder recorder(rec, ro);
    auto maps = pub.create_writer(topics::kSensorMap);
    auto poses = pub.create_writer(topics::kSensorPose);
    ASSERT_TRUE(maps.wait_for_matched(1, 20s));
    ASSERT_TRUE(poses.wait_for_matched(1, 20s));
    const auto until = std::chrono::steady_clock::now() + 20s;
    while (recorder.matched_writers() < 2 && std::chrono::steady_clock::now() < until)
      recorder.spin_once(20ms);
    ASSERT_EQ(recorder.matched_writers(), 2);
    maps.write(map);
    poses.write(locked);
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (recorder.messages() < 2 && std::chrono::steady_clock::now() < deadline)
      recorder.spin_once(50ms);
    ASSERT_EQ(recorder.messages(), 2U);
    EXPECT_EQ(recorder.viz_messages(), 4U);  // local map; scene, pose, tf
    recorder.close();
  }
  mcap::Reader file(dir / "viz.mcap");
  std::map<std::string, std::string> schema_of;
  for (const auto& [id, ch] : file.channels()) {
    const auto& schema = file.schemas().at(ch.schema_id);
    schema_of[ch.topic] = schema.name;
    EXPECT_EQ(ch.message_encoding, "cdr") << ch.topic;
    EXPECT_EQ(schema.encoding, ch.topic[0] == '/' ? "ros2msg" : "omgidl") << ch.topic;
  }
  EXPECT_EQ(schema_of, (std::map<std::string, std::string>{
                           {"sensornet/sensor/local_map", "sensornet::msg::OccupancyGrid"},
                           {"sensornet/fusion/sensor_pose", "sensornet::msg::SensorPoseEstimate"},
                           {"/sensors/s1/local_map", "nav_msgs/msg/OccupancyGrid"},
                           {"/sensors/s1/pose", "geometry_msgs/msg/PoseWithCovarianceStamped"},
                           {"/sensors/scene", "foxglove_msgs/msg/SceneUpdate"},
                           {"/tf", "tf2_msgs/msg/TFMessage"}}));
  const auto raw = file.read_messages({.topics = {"sensornet/sensor/local_map"}});
  const auto drawn = file.read_messages({.topics = {"/sensors/s1/local_map"}});
  ASSERT_EQ(raw.size(), 1U);
  ASSERT_EQ(drawn.size(), 1U);
  EXPECT_EQ(drawn[0].log_time, raw[0].log_time);
  EXPECT_EQ(drawn[0].data, viz::occupancy_grid(cdr::decode<OccupancyGrid>(raw[0].data)));
  // sensornet's own readers see the raw channels alone.
  recording::RecordingReader reader({dir / "viz.mcap"});
  EXPECT_EQ(reader.channels().size(), 2U);
  uint64_t played = 0;
  const auto stats = reader.play({}, [&](const recording::RecordedMessage&) {
    ++played;
    return true;
  });
  EXPECT_EQ(played, 2U);
  EXPECT_EQ(stats.unknown_channels, 4U);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Vendors, RecordReplay,
                         ::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds),
                         [](const auto& p) { return std::string(dds::to_string(p.param)); });

// The forced race in one function: odometry written at 10.0 s and 10.1 s whose history the
// recorder got only at 11.0 s, after a pose written at 10.5 s that it got at once. Reception
// order would put the pose first; the source times keep the odometry before it.
TEST(RecordLogTime, ALateHistoryKeepsItsPlaceOnTheTimeline) {
  constexpr int64_t kS = 1'000'000'000;
  const int64_t started = 9 * kS;
  const auto at = [&](int64_t written, int64_t received) {
    return record::log_time_of({.source_timestamp_ns = written, .reception_timestamp_ns = received},
                               started);
  };
  const uint64_t odom0 = at(10 * kS, 11 * kS);
  const uint64_t odom1 = at(10 * kS + kS / 10, 11 * kS);
  const uint64_t pose = at(10 * kS + kS / 2, 10 * kS + kS / 2 + 1000);
  EXPECT_EQ(odom0, static_cast<uint64_t>(10 * kS));
  EXPECT_LT(odom0, odom1);
  EXPECT_LT(odom1, pose);
  // Before the recorder started (a latched map from long ago, a clock in 1970): reception.
  EXPECT_EQ(at(5 * kS, 9 * kS + 7), static_cast<uint64_t>(9 * kS + 7));
  EXPECT_EQ(at(0, 10 * kS), static_cast<uint64_t>(10 * kS));
  // A writer's clock ahead of the recorder's: reception.
  EXPECT_EQ(at(12 * kS, 10 * kS), static_cast<uint64_t>(10 * kS));
  // No reception time (never negative on the timeline).
  EXPECT_EQ(at(10 * kS, -1), 0U);
}

TEST(ReplayOptions, RemapRulesAndBadRanges) {
  EXPECT_EQ(record::parse_remap("a/b:=c/d"), (std::pair<std::string, std::string>{"a/b", "c/d"}));
  EXPECT_EQ(record::parse_remap("a=c"), (std::pair<std::string, std::string>{"a", "c"}));
  EXPECT_THROW((void)record::parse_remap("nothing"), std::invalid_argument);
  EXPECT_THROW((void)record::parse_remap(":=x"), std::invalid_argument);
}

}  // namespace
}  // namespace sensornet

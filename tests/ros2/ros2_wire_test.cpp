// sensornet-ros2 on the wire as ROS 2 would read it: on one vendor the system's topics, on the
// other the facade; readers of this process, on the first vendor, take every rt/ topic by its
// ROS 2 type name (they match on that name alone, as ROS 2's do) with the QoS ROS 2 readers ask
// for, and get exactly the bytes common/viz makes of what was published. The bytes then go to
// tests/ros2/js/check_ros2.cjs, which decodes them with the ROS message definitions Foxglove
// ships (@foxglove/rosmsg-msgs-common) and writes them again, byte for byte.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/dds/topics.hpp"
#include "sensornet/ros2/ros2_topics.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/fixtures.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "sensornet/viz/viz_converter.hpp"
#include "vendor_param.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
using Json = nlohmann::json;
using Bytes = std::vector<uint8_t>;

struct Expected {
  std::string type;       // ROS 2 type
  std::set<Bytes> bytes;  // any of these (a topic may carry several messages)
  Json expect;            // fields check_ros2.cjs compares
};

Json time_json(const Time& t) { return {{"sec", t.sec}, {"nanosec", t.nanosec}}; }

Json grid_expect(const OccupancyGrid& m) {
  return {{"header", {{"stamp", time_json(m.header.stamp)}, {"frame_id", m.header.frame_id}}},
          {"info",
           {{"width", m.width},
            {"height", m.height},
            {"resolution", m.resolution},
            {"origin", {{"position", {{"x", m.origin.x}, {"y", m.origin.y}, {"z", 0.0}}}}}}},
          {"data", m.data}};
}

// A float array as check_ros2.cjs takes one: its length and each finite element by index
// (JSON has no NaN or infinity, which a scan's ranges hold where no echo came).
Json floats_expect(const std::vector<float>& v) {
  Json j = {{"length", v.size()}};
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) j[std::to_string(i)] = v[i];
  return j;
}

Json scan_expect(const LaserScan& m) {
  const float angle_max = m.angle_min + static_cast<float>(m.ranges.size() - 1) * m.angle_increment;
  return {{"header", {{"stamp", time_json(m.header.stamp)}, {"frame_id", m.header.frame_id}}},
          {"angle_min", m.angle_min},
          {"angle_max", angle_max},
          {"angle_increment", m.angle_increment},
          {"range_min", m.range_min},
          {"range_max", m.range_max},
          {"ranges", floats_expect(m.ranges)},
          {"intensities", floats_expect(m.intensities)}};
}

class Ros2Wire : public ::testing::TestWithParam<dds::Vendor> {};

TEST_P(Ros2Wire, EveryTopicArrivesUnderItsRosNameAndTypeWithRos2sBytes) {
  const testing::DomainLease domain;
  const dds::Vendor system = GetParam();
  testing::ChildProcess facade(
      {SENSORNET_ROS2, "--dds", std::string(dds::to_string(dds::other(system))), "--domain",
       std::to_string(domain.id()), "--loopback", "--stats", "0", "--log-level", "warn"});
  const std::string first = facade.read_line();
  ASSERT_EQ(first.rfind("ros2: publishing on domain " + std::to_string(domain.id()), 0), 0U)
      << first;

  // What the system publishes: every kind the facade turns into a ROS 2 topic.
  auto global = testing::make_fixture<OccupancyGrid>("g", {.grid_width = 200, .grid_height = 120});
  global.map_id = "fusion";
  global.header.frame_id = "map";
  auto robot_map = testing::make_fixture<OccupancyGrid>("r", {.grid_width = 90, .grid_height = 70});
  robot_map.map_id = "robot";
  robot_map.header.frame_id = "map";
  auto local = testing::make_fixture<OccupancyGrid>("s1", {.grid_width = 60, .grid_height = 40});
  local.map_id = "s-1";
  local.header.frame_id = "s-1";
  auto sensor_scan = testing::make_fixture<LaserScan>("s1");
  sensor_scan.sensor_id = "s-1";
  sensor_scan.header.frame_id = "s-1_laser";
  auto robot_scan = testing::make_fixture<LaserScan>("robot");
  robot_scan.header.frame_id = "laser";
  SensorPoseEstimate e = testing::make_fixture<SensorPoseEstimate>("s1");
  e.sensor_id = "s-1";
  e.state = RegistrationState::kLocked;
  e.header.frame_id = "map";
  auto odom = testing::make_fixture<Odometry>("robot");
  odom.header.frame_id = "odom";
  auto pose = testing::make_fixture<RobotPose>("robot");
  pose.header.stamp = odom.header.stamp;
  auto trajectory = testing::make_fixture<Trajectory>("robot");

  // What ROS 2 should see: the same messages through common/viz, in the order they go out.
  std::map<std::string, Expected> expected;
  viz::VizConverter viz;
  const auto expect = [&](std::string_view topic, const auto& m) {
    for (viz::VizMessage& v : viz.on(topic, m)) {
      if (v.schema == &viz::scene_update_schema()) continue;
      Expected& x = expected[v.topic];
      x.type = v.schema->name;
      x.bytes.insert(std::move(v.bytes));
    }
  };
  expect(topics::kGlobalMap.name, global);
  expect(topics::kRobotMap.name, robot_map);
  expect(topics::kSensorMap.name, local);
  expect(topics::kSensorPose.name, e);
  expect(topics::kRobotTrajectory.name, trajectory);
  expect(topics::kRobotOdometry.name, odom);
  expect(topics::kSensorScan.name, sensor_scan);
  expect(topics::kRobotScan.name, robot_scan);
  expect(topics::kRobotPose.name, pose);
  expected["/odom"] = {
      std::string(viz::odometry_schema().name), {viz::odometry(odom, "base_link")}, {}};
  expected["/map"].expect = grid_expect(global);
  expected["/robot/map"].expect = grid_expect(robot_map);
  expected["/sensors/s-1/local_map"].expect = grid_expect(local);
  expected["/sensors/s-1/scan"].expect = scan_expect(sensor_scan);
  expected["/robot/scan"].expect = scan_expect(robot_scan);
  expected["/sensors/s-1/pose"].expect = {
      {"header", {{"frame_id", "map"}}},
      {"pose",
       {{"pose",
         {{"position", {{"x", e.pose.pose.x}, {"y", e.pose.pose.y}, {"z", 0.0}}},
          {"orientation",
           {{"z", std::sin(e.pose.pose.theta / 2)}, {"w", std::cos(e.pose.pose.theta / 2)}}}}}}}};
  expected["/odom"].expect = {
      {"header", {{"stamp", time_json(odom.header.stamp)}, {"frame_id", "odom"}}},
      {"child_frame_id", "base_link"},
      {"pose", {{"pose", {{"position", {{"x", odom.pose.pose.x}, {"y", odom.pose.pose.y}}}}}}},
      {"twist",
       {{"twist", {{"linear", {{"x", odom.twist.vx}}}, {"angular", {{"z", odom.twist.omega}}}}}}}};
  expected["/robot/path"].expect = {{"header", {{"frame_id", "map"}}}};
  for (const std::string t :
       {"/map", "/robot/map", "/sensors/s-1/local_map", "/sensors/s-1/scan", "/robot/scan",
        "/sensors/s-1/pose", "/robot/path", "/odom", "/tf", "/tf_static"})
    ASSERT_TRUE(expected.count(t)) << t << ": common/viz made nothing for it";

  dds::Participant p(testing::loopback_options(system, domain.id(), "ros2_test"));
  // The ROS 2 side: a reader per topic, by ROS 2's names, with the QoS a ROS 2 reader asks
  // for (ROS's default reliable + volatile; best effort for scans) but transient local where
  // the topic is latched, which is what a late RViz2 needs to see the maps.
  std::map<std::string, Bytes> received;
  std::vector<dds::Reader<dds::SerializedSample>> readers;
  for (const auto& [topic, x] : expected) {
    // A sensor id ROS 2 cannot take as it is ("s-1"): its topics are under a legal name.
    const std::string ros_topic = ros2::ros_topic_name(topic);
    readers.push_back(p.create_serialized_reader(
        ros2::dds_type_name(x.type), ros2::dds_topic_name(ros_topic), ros2::ros_qos(ros_topic)));
    readers.back().on_sample(
        [&received, topic = topic](const dds::Sample<dds::SerializedSample>& s) {
          received[topic] = s.data.bytes;
        });
  }
  auto w_global = p.create_writer(topics::kGlobalMap);
  auto w_robot_map = p.create_writer(topics::kRobotMap);
  auto w_local = p.create_writer(topics::kSensorMap);
  auto w_pose = p.create_writer(topics::kSensorPose);
  auto w_trajectory = p.create_writer(topics::kRobotTrajectory);
  auto w_odom = p.create_writer(topics::kRobotOdometry);
  auto w_sensor_scan = p.create_writer(topics::kSensorScan);
  auto w_robot_scan = p.create_writer(topics::kRobotScan);
  auto w_robot_pose = p.create_writer(topics::kRobotPose);
  w_global.write(global);
  w_robot_map.write(robot_map);
  w_local.write(local);
  w_pose.write(e);
  w_trajectory.write(trajectory);
  // The volatile ones again until everything came (a reader matched late misses a sample
  // once); the same messages each time, so the bytes expected do not change.
  const auto deadline = std::chrono::steady_clock::now() + 90s;  // a give-up bound
  while (received.size() < expected.size() && std::chrono::steady_clock::now() < deadline) {
    w_odom.write(odom);
    w_sensor_scan.write(sensor_scan);
    w_robot_scan.write(robot_scan);
    w_robot_pose.write(pose);
    p.spin_once(50ms);
  }
  for (const auto& [topic, x] : expected) {
    ASSERT_TRUE(received.count(topic))
        << topic << " (" << ros2::dds_type_name(x.type) << ") never arrived";
    // /tf and /tf_static depend on the order the facade saw the topics in: decoded below.
    if (topic == "/tf" || topic == "/tf_static") continue;
    EXPECT_TRUE(x.bytes.count(received[topic]))
        << topic << ": " << received[topic].size() << " bytes, not what common/viz makes";
  }

  // The independent decode, with ROS's own message definitions.
  const std::filesystem::path dir = std::filesystem::path(SENSORNET_TEST_OUT) /
                                    ("ros2_wire_" + std::string(dds::to_string(system)));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Json manifest = {{"messages", Json::array()}};
  for (const auto& [topic, x] : expected) {
    std::string file = topic.substr(1);
    std::replace(file.begin(), file.end(), '/', '_');
    file += ".cdr";
    std::ofstream(dir / file, std::ios::binary)
        .write(reinterpret_cast<const char*>(received[topic].data()),
               static_cast<std::streamsize>(received[topic].size()));
    const std::string ros_topic = ros2::ros_topic_name(topic);
    manifest["messages"].push_back({{"topic", ros_topic},
                                    {"dds_topic", ros2::dds_topic_name(ros_topic)},
                                    {"type", x.type},
                                    {"dds_type", ros2::dds_type_name(x.type)},
                                    {"file", file},
                                    {"expect", x.expect.is_null() ? Json::object() : x.expect}});
  }
  std::ofstream(dir / "manifest.json") << manifest.dump(1);
  testing::ChildProcess check({"/usr/bin/env", "NODE_PATH=" SENSORNET_NPM_DIR "/node_modules",
                               "node", SENSORNET_CHECK_ROS2_JS, (dir / "manifest.json").string()},
                              {.stderr_to_stdout = true});
  const std::string output = check.read_all();
  const int rc = check.wait();
  if (rc == 77 || rc == 127) GTEST_SKIP() << "node or npm packages missing:\n" << output;
  EXPECT_EQ(rc, 0) << output;
}

INSTANTIATE_TEST_SUITE_P(Vendors, Ros2Wire, testing::all_vendors(), testing::vendor_name);

TEST(Ros2Names, TopicsAndTypesAreNamedAsRos2NamesThem) {
  EXPECT_EQ(ros2::dds_topic_name("/map"), "rt/map");
  EXPECT_EQ(ros2::dds_topic_name("/sensors/s1/scan"), "rt/sensors/s1/scan");
  EXPECT_EQ(ros2::dds_type_name("sensor_msgs/msg/LaserScan"), "sensor_msgs::msg::dds_::LaserScan_");
  EXPECT_EQ(ros2::dds_type_name("tf2_msgs/msg/TFMessage"), "tf2_msgs::msg::dds_::TFMessage_");
  for (const char* bad :
       {"LaserScan", "sensor_msgs/LaserScan", "sensor_msgs/srv/X", "/msg/X", "sensor_msgs/msg/"})
    EXPECT_THROW(ros2::dds_type_name(bad), std::invalid_argument) << bad;
}

TEST(Ros2Names, TopicsAreMadeLegalRos2Names) {
  EXPECT_EQ(ros2::ros_topic_name("/sensors/e-room-s/scan"), "/sensors/e_room_s/scan");
  EXPECT_EQ(ros2::ros_topic_name("/sensors/3/pose"), "/sensors/_3/pose");
  EXPECT_EQ(ros2::ros_topic_name("/sensors/s 1.a/scan"), "/sensors/s_1_a/scan");
  EXPECT_EQ(ros2::ros_topic_name("/sensors//x/"), "/sensors/x");
  EXPECT_EQ(ros2::ros_topic_name("/map"), "/map");
  EXPECT_EQ(ros2::ros_topic_name("/tf_static"), "/tf_static");
}

TEST(Ros2Names, QosIsWhatARos2PublisherOfEachOffers) {
  using Q = dds::QosSettings;
  EXPECT_EQ(ros2::ros_qos("/sensors/s-1/scan"),
            (Q{.reliable = false, .transient_local = false, .depth = 5}));
  EXPECT_EQ(ros2::ros_qos("/tf"), (Q{.reliable = true, .transient_local = false, .depth = 100}));
  EXPECT_EQ(ros2::ros_qos("/tf_static"),
            (Q{.reliable = true, .transient_local = true, .depth = 100}));
  EXPECT_EQ(ros2::ros_qos("/odom"), (Q{.reliable = true, .transient_local = false, .depth = 10}));
  EXPECT_EQ(ros2::ros_qos("/map"), (Q{.reliable = true, .transient_local = true, .depth = 1}));
}

}  // namespace
}  // namespace sensornet

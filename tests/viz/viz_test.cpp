// common/viz: the ROS 2 bytes at the offsets ROS 2's CDR puts them, schemas that name every
// type they use, and the transforms: map -> odom -> base_link is the robot's pose, a locked
// sensor's frame stands at its estimate. (The independent decode, with the npm packages
// Foxglove itself uses, is tests/viz/js/check_viz.cjs over a whole recording.)

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sensornet/dds/topics.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/viz/ros_messages.hpp"
#include "sensornet/viz/ros_schemas.hpp"
#include "sensornet/viz/viz_converter.hpp"

namespace sensornet::viz {
namespace {

// A reader of the same format, offsets counted as ROS 2 counts them.
struct Cursor {
  const std::vector<uint8_t>& b;
  std::size_t pos = 4;
  void align(std::size_t n) {
    while ((pos - 4) % n != 0) ++pos;
  }
  template <class P>
  P get() {
    align(sizeof(P));
    P v;
    std::memcpy(&v, b.data() + pos, sizeof(P));
    pos += sizeof(P);
    return v;
  }
  std::string str() {
    const auto n = get<uint32_t>();
    std::string s(reinterpret_cast<const char*>(b.data() + pos), n - 1);
    EXPECT_EQ(b[pos + n - 1], 0) << "string without its NUL";
    pos += n;
    return s;
  }
  Pose2D pose() {
    Pose2D p{get<double>(), get<double>(), 0.0};
    EXPECT_EQ(get<double>(), 0.0);  // z
    EXPECT_EQ(get<double>(), 0.0);  // qx
    EXPECT_EQ(get<double>(), 0.0);  // qy
    const double qz = get<double>(), qw = get<double>();
    EXPECT_NEAR(qz * qz + qw * qw, 1.0, 1e-12);
    p.theta = 2.0 * std::atan2(qz, qw);
    return p;
  }
};

TEST(VizMessages, AnOccupancyGridIsLaidOutAsNavMsgs) {
  OccupancyGrid g;
  g.header = {Time{12, 345}, "map"};
  g.map_id = "robot";
  g.resolution = 0.05;
  g.width = 3;
  g.height = 2;
  g.origin = {-1.5, 2.25, 0.5};
  g.data = {-1, 0, 100, 50, 0, -1};
  const std::vector<uint8_t> b = occupancy_grid(g);
  ASSERT_EQ(std::vector<uint8_t>(b.begin(), b.begin() + 4), (std::vector<uint8_t>{0, 1, 0, 0}));
  Cursor c{b};
  EXPECT_EQ(c.get<int32_t>(), 12);
  EXPECT_EQ(c.get<uint32_t>(), 345U);
  EXPECT_EQ(c.str(), "map");
  EXPECT_EQ(c.get<int32_t>(), 12);  // map_load_time
  EXPECT_EQ(c.get<uint32_t>(), 345U);
  EXPECT_EQ(c.get<float>(), 0.05F);
  EXPECT_EQ(c.get<uint32_t>(), 3U);
  EXPECT_EQ(c.get<uint32_t>(), 2U);
  const Pose2D o = c.pose();
  EXPECT_EQ(o.x, -1.5);
  EXPECT_EQ(o.y, 2.25);
  EXPECT_NEAR(o.theta, 0.5, 1e-15);
  ASSERT_EQ(c.get<uint32_t>(), 6U);
  for (const int8_t v : g.data) EXPECT_EQ(static_cast<int8_t>(b[c.pos++]), v);
  EXPECT_EQ(c.pos, b.size()) << "bytes after the last field";
}

TEST(VizMessages, AScanHasItsAngleMaxAndEveryRange) {
  LaserScan s;
  s.header = {Time{1, 2}, "s0"};
  s.angle_min = -2.0F;
  s.angle_increment = 0.01F;
  s.range_max = 5.6F;
  s.ranges = {1.0F, 2.5F, 0.0F, 5.0F};
  s.intensities = {};
  const std::vector<uint8_t> b = laser_scan(s);
  Cursor c{b};
  c.get<int32_t>();
  c.get<uint32_t>();
  EXPECT_EQ(c.str(), "s0");
  EXPECT_EQ(c.get<float>(), -2.0F);
  EXPECT_EQ(c.get<float>(), -2.0F + 3.0F * 0.01F);
  EXPECT_EQ(c.get<float>(), 0.01F);
  for (int k = 0; k < 3; ++k) c.get<float>();  // time increment, scan time, range min
  EXPECT_EQ(c.get<float>(), 5.6F);
  ASSERT_EQ(c.get<uint32_t>(), 4U);
  for (const float r : s.ranges) EXPECT_EQ(c.get<float>(), r);
  EXPECT_EQ(c.get<uint32_t>(), 0U);
  EXPECT_EQ(c.pos, b.size());
}

TEST(VizMessages, ThePlanarCovarianceGoesToXYAndYaw) {
  SensorPoseEstimate e;
  e.header = {Time{3, 0}, "map"};
  e.sensor_id = "s1";
  e.pose.pose = {1.0, 2.0, -0.25};
  e.pose.covariance = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const std::vector<uint8_t> b = pose_with_covariance(e);
  Cursor c{b};
  c.get<int32_t>();
  c.get<uint32_t>();
  EXPECT_EQ(c.str(), "map");
  const Pose2D p = c.pose();
  EXPECT_EQ(p.x, 1.0);
  EXPECT_NEAR(p.theta, -0.25, 1e-15);
  double cov[36];
  for (double& v : cov) v = c.get<double>();
  const std::size_t ros[3] = {0, 1, 5};
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = 0; j < 6; ++j) {
      double want = 0.0;
      for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t bb = 0; bb < 3; ++bb)
          if (ros[a] == i && ros[bb] == j) want = e.pose.covariance[a * 3 + bb];
      EXPECT_EQ(cov[i * 6 + j], want) << i << "," << j;
    }
  EXPECT_EQ(c.pos, b.size());
}

// Every type a schema's fields name is a primitive or has its own "MSG:" section: a decoder
// given the schema alone can read the bytes.
TEST(VizSchemas, EveryTypeUsedIsDefined) {
  const std::set<std::string> primitives = {"bool",   "byte",    "char",    "int8",   "uint8",
                                            "int16",  "uint16",  "int32",   "uint32", "int64",
                                            "uint64", "float32", "float64", "string"};
  for (const RosSchema* s :
       {&occupancy_grid_schema(), &laser_scan_schema(), &path_schema(),
        &pose_with_covariance_stamped_schema(), &tf_message_schema(), &scene_update_schema()}) {
    std::istringstream in(s->text);
    std::string line, package(s->name.substr(0, s->name.find('/')));
    std::set<std::string> defined, used;
    while (std::getline(in, line)) {
      if (line.rfind("MSG: ", 0) == 0) {
        defined.insert(line.substr(5));
        package = line.substr(5, line.find('/') - 5);
        continue;
      }
      if (line.empty() || line[0] == '=' || line.find('=') != std::string::npos) continue;
      std::string type = line.substr(0, line.find(' '));
      type = type.substr(0, type.find('['));
      if (primitives.count(type)) continue;
      used.insert(type.find('/') == std::string::npos ? package + "/" + type : type);
    }
    for (const std::string& t : used) EXPECT_TRUE(defined.count(t)) << s->name << " uses " << t;
    EXPECT_EQ(used, defined) << s->name << ": a section no field uses";
  }
}

Pose2D pose_of(const VizMessage& m, std::size_t k = 0) {
  Cursor c{m.bytes};
  const auto n = c.get<uint32_t>();
  EXPECT_LT(k, n);
  Pose2D p;
  for (std::size_t i = 0; i <= k; ++i) {
    c.get<int32_t>();
    c.get<uint32_t>();
    c.str();
    c.str();
    p = c.pose();
  }
  return p;
}

TEST(VizConverter, MapOdomAndBaseLinkComposeToTheRobotsPose) {
  VizConverter v;
  const std::string odom_topic(topics::kRobotOdometry.name), pose_topic(topics::kRobotPose.name);
  Odometry o;
  o.header = {Time{10, 0}, "odom"};
  o.pose.pose = {3.0, -1.0, 0.7};
  const auto from_odom = v.on(odom_topic, o);
  ASSERT_EQ(from_odom.size(), 1U);
  EXPECT_EQ(from_odom[0].topic, "/tf");
  Odometry later = o;  // newer than the pose: not the one it goes with
  later.header.stamp = Time{10, 500'000'000};
  later.pose.pose = {3.5, -1.0, 0.7};
  v.on(odom_topic, later);
  RobotPose r;
  r.header = {Time{10, 100'000'000}, "map"};
  r.pose.pose = {5.0, 2.0, -1.2};
  const auto from_pose = v.on(pose_topic, r);
  ASSERT_EQ(from_pose.size(), 1U);
  const Pose2D map_odom = pose_of(from_pose[0]);
  const Pose2D back = geometry::compose(map_odom, o.pose.pose);
  EXPECT_NEAR(back.x, r.pose.pose.x, 1e-12);
  EXPECT_NEAR(back.y, r.pose.pose.y, 1e-12);
  EXPECT_NEAR(std::remainder(back.theta - r.pose.pose.theta, 2 * M_PI), 0.0, 1e-12);
}

TEST(VizConverter, OnlyALockPlacesTheSensorsFrameAndEveryEstimateIsInTheScene) {
  VizConverter v;
  const std::string topic(topics::kSensorPose.name);
  SensorPoseEstimate e;
  e.header = {Time{4, 0}, "map"};
  e.sensor_id = "hall";
  e.pose.pose = {1.0, 2.0, 0.3};
  auto topics_of = [](const std::vector<VizMessage>& out) {
    std::vector<std::string> t;
    for (const auto& m : out) t.push_back(m.topic);
    return t;
  };
  EXPECT_EQ(topics_of(v.on(topic, e)), (std::vector<std::string>{"/sensors/scene"}));
  e.state = RegistrationState::kSearching;
  EXPECT_EQ(topics_of(v.on(topic, e)),
            (std::vector<std::string>{"/sensors/scene", "/sensors/hall/pose"}));
  e.state = RegistrationState::kLocked;
  const auto locked = v.on(topic, e);
  EXPECT_EQ(topics_of(locked),
            (std::vector<std::string>{"/sensors/scene", "/sensors/hall/pose", "/tf"}));
  const Pose2D p = pose_of(locked[2]);
  EXPECT_EQ(p.x, 1.0);
  EXPECT_EQ(p.y, 2.0);
  EXPECT_NEAR(p.theta, 0.3, 1e-15);
  EXPECT_EQ(locked[0].schema, &scene_update_schema());
}

TEST(VizConverter, AScanInAFrameOfItsOwnGetsOneStaticTransform) {
  VizConverter v;
  LaserScan s;
  s.header = {Time{1, 0}, "robot_laser"};
  s.ranges = {1.0F};
  const std::string topic(topics::kRobotScan.name);
  const auto first = v.on(topic, s);
  ASSERT_EQ(first.size(), 2U);
  EXPECT_EQ(first[0].topic, "/tf_static");
  EXPECT_EQ(first[1].topic, "/robot/scan");
  EXPECT_EQ(v.on(topic, s).size(), 1U) << "the static transform again";
  // Topics with nothing to draw give nothing.
  EXPECT_TRUE(v.on(topics::kStatus.name, NodeStatus{}).empty());
  EXPECT_TRUE(v.on(topics::kRobotSubmap.name, OccupancyGrid{}).empty());
}

}  // namespace
}  // namespace sensornet::viz

#include "sensornet/testing/fixtures.hpp"

#include <cmath>
#include <limits>

namespace sensornet::testing {
namespace {

// A small deterministic generator (SplitMix64) seeded from the key.
class Generator {
 public:
  explicit Generator(const std::string& key) {
    for (char c : key) state_ = state_ * 131 + static_cast<unsigned char>(c);
  }
  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
  float uniformf(float lo, float hi) { return static_cast<float>(uniform(lo, hi)); }
  uint32_t below(uint32_t n) { return static_cast<uint32_t>(next() % n); }

 private:
  uint64_t state_ = 0x5eed;
};

Header header(Generator& g, const std::string& frame) {
  return Header{Time{static_cast<int32_t>(1'700'000'000 + g.below(1000)), g.below(1'000'000'000)},
                frame};
}

Pose2D pose(Generator& g) {
  return Pose2D{g.uniform(-50, 50), g.uniform(-50, 50), g.uniform(-M_PI, M_PI)};
}

Pose2DWithCovariance pose_cov(Generator& g) {
  Pose2DWithCovariance p{pose(g), {}};
  for (auto& c : p.covariance) c = g.uniform(-1, 1);
  return p;
}

}  // namespace

template <>
LaserScan make_fixture<LaserScan>(const std::string& key, const FixtureOptions&) {
  Generator g(key + "/scan");
  LaserScan s;
  s.header = header(g, key + "_laser");
  s.sensor_id = key;
  s.angle_min = -2.0944F;
  s.angle_increment = 0.00613592F;
  s.time_increment = 0.0001F;
  s.scan_time = 0.1F;
  s.range_min = 0.02F;
  s.range_max = 5.6F;
  s.ranges.resize(683);
  for (auto& r : s.ranges) r = g.uniformf(0.02F, 5.6F);
  s.ranges[7] = std::numeric_limits<float>::infinity();  // a no-return beam
  s.ranges[8] = 0.0F;
  s.intensities.resize(key.size() % 2 == 0 ? 683 : 0);  // present for some keys only
  for (auto& i : s.intensities) i = g.uniformf(0, 4000);
  return s;
}

template <>
OccupancyGrid make_fixture<OccupancyGrid>(const std::string& key, const FixtureOptions& o) {
  Generator g(key + "/grid");
  OccupancyGrid m;
  m.header = header(g, "map");
  m.map_id = key;
  m.resolution = 0.05;
  m.width = o.grid_width;
  m.height = o.grid_height;
  m.origin = pose(g);
  m.data.resize(std::size_t{m.width} * m.height);
  for (auto& c : m.data) {
    const uint32_t v = g.below(102);
    c = static_cast<int8_t>(v == 101 ? -1 : static_cast<int>(v));
  }
  return m;
}

template <>
Odometry make_fixture<Odometry>(const std::string& key, const FixtureOptions&) {
  Generator g(key + "/odom");
  return Odometry{header(g, "odom"), key, pose_cov(g),
                  Twist2D{g.uniform(-1, 1), g.uniform(-1, 1), g.uniform(-2, 2)}};
}

template <>
RobotPose make_fixture<RobotPose>(const std::string& key, const FixtureOptions&) {
  Generator g(key + "/pose");
  return RobotPose{header(g, "map"), key, pose_cov(g)};
}

template <>
Trajectory make_fixture<Trajectory>(const std::string& key, const FixtureOptions&) {
  Generator g(key + "/trajectory");
  Trajectory t{header(g, "map"), key, {}};
  t.poses.resize(500 + g.below(500));
  for (auto& p : t.poses) p = TimedPose2D{header(g, "").stamp, pose(g)};
  return t;
}

template <>
SensorPoseEstimate make_fixture<SensorPoseEstimate>(const std::string& key, const FixtureOptions&) {
  Generator g(key + "/estimate");
  SensorPoseEstimate e{header(g, "map"),
                       key,
                       pose_cov(g),
                       g.uniform(0, 1),
                       g.uniform(0, 1),
                       static_cast<RegistrationState>(g.below(4)),
                       "lock withdrawn: \"" + key + "\" moved 1.5 m, 2 deg"};
  return e;
}

template <>
NodeStatus make_fixture<NodeStatus>(const std::string& key, const FixtureOptions&) {
  Generator g(key + "/status");
  NodeStatus s;
  s.header = header(g, "");
  s.node_id = key;
  s.role = "sensor";
  s.version = "0.1.0";
  s.vendor = "fastdds";
  s.uptime_s = g.uniform(0, 1e5);
  s.health = static_cast<HealthLevel>(g.below(3));
  for (const char* name : {"scans", "maps_published", "bad_frames"}) {
    s.counters.push_back(Counter{name, g.next()});
  }
  s.last_error = key.size() % 2 == 0 ? "" : "serial: checksum mismatch in frame 12";
  return s;
}

template <>
MotionEvent make_fixture<MotionEvent>(const std::string& key, const FixtureOptions&) {
  Generator g(key + "/motion");
  MotionEvent e;
  e.header = header(g, key + "_laser");
  e.sensor_id = key;
  e.points.resize(1 + g.below(40));
  for (auto& p : e.points) p = Point2D{g.uniform(-5, 5), g.uniform(-5, 5)};
  e.point_count = static_cast<uint32_t>(e.points.size());
  e.region_min = Point2D{-5, -5};
  e.region_max = Point2D{5, 5};
  e.centroid = Point2D{g.uniform(-1, 1), g.uniform(-1, 1)};
  return e;
}

}  // namespace sensornet::testing

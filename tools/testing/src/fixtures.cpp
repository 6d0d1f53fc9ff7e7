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

template <>
RobotGraph make_fixture<RobotGraph>(const std::string& key, const FixtureOptions&) {
  Generator g(key + "/graph");
  RobotGraph r;
  r.header = header(g, "map");
  r.robot_id = key;
  r.revision = g.next();
  r.nodes.resize(2 + g.below(60));
  for (std::size_t i = 0; i < r.nodes.size(); ++i) {
    GraphNode& n = r.nodes[i];
    n.pose = pose(g);
    n.kind = static_cast<uint16_t>(1 + g.below(2));
    n.fixed = i == 0;  // the gauge
    if (n.kind == 2) r.submap_nodes.push_back(static_cast<uint32_t>(i));
  }
  if (r.submap_nodes.empty()) r.submap_nodes.push_back(1);
  const auto count = static_cast<uint32_t>(r.nodes.size());
  r.edges.resize(1 + g.below(100));
  for (GraphEdge& e : r.edges) {
    e.from = g.below(count);
    e.to = (e.from + 1 + g.below(count - 1)) % count;
    e.measured = pose(g);
    // Symmetric with a dominant diagonal: positive definite, as a real edge's is.
    for (std::size_t row = 0; row < 3; ++row) {
      for (std::size_t col = row; col < 3; ++col) {
        const double v = row == col ? g.uniform(10, 1e4) : g.uniform(-1, 1);
        e.information[row * 3 + col] = e.information[col * 3 + row] = v;
      }
    }
    e.loss = static_cast<uint8_t>(g.below(3));
    e.loss_scale = g.uniform(0.5, 10);
    e.active = g.below(4) != 0;
  }
  return r;
}

}  // namespace sensornet::testing

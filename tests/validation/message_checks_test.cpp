// The boundary checks: each malformed field of each message type is rejected with its own
// reason, the well-formed message passes, and the bounds come from the `input:` section.

#include "sensornet/validation/message_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "sensornet/config/config_node.hpp"

namespace sensornet::validation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

OccupancyGrid good_map() {
  OccupancyGrid m;
  m.map_id = "s0";
  m.resolution = 0.05;
  m.width = 20;
  m.height = 10;
  m.origin = {-0.5, -0.25, 0.0};
  m.data.assign(200, 0);
  m.data[3] = 100;
  m.data[4] = -1;
  return m;
}

LaserScan good_scan() {
  LaserScan s;
  s.sensor_id = "s0";
  s.angle_min = -2.0F;
  s.angle_increment = 0.01F;
  s.time_increment = 1e-4F;
  s.scan_time = 0.1F;
  s.range_min = 0.02F;
  s.range_max = 5.6F;
  s.ranges.assign(400, 2.0F);
  s.ranges[0] = kInf;   // no return
  s.ranges[1] = -kInf;  // too close
  return s;
}

std::string reason(const std::optional<Rejection>& r) { return r ? r->reason : "(passed)"; }

struct MapCase {
  const char* name;
  std::function<void(OccupancyGrid&)> spoil;
  const char* reason;
};

class BadMap : public testing::TestWithParam<MapCase> {};

TEST(MessageChecks, WellFormedMessagesPass) {
  const InputBounds b;
  EXPECT_FALSE(check_map(good_map(), b)) << reason(check_map(good_map(), b));
  EXPECT_FALSE(check_scan(good_scan(), b)) << reason(check_scan(good_scan(), b));
  Odometry o;
  o.robot_id = "robot";
  o.pose.pose = {12.0, -3.0, 3.0};
  EXPECT_FALSE(check_odometry(o, b));
  SensorPoseEstimate e;
  e.sensor_id = "s0";
  e.fit_score = kNaN;  // not judged yet
  e.overlap = 1.0;
  EXPECT_FALSE(check_estimate(e, b));
  MotionEvent m;
  m.sensor_id = "s0";
  m.points = {{1.0, 2.0}, {1.5, 2.5}};
  m.point_count = 2;
  EXPECT_FALSE(check_motion(m, b));
  NodeStatus st;
  st.node_id = "s0";
  st.uptime_s = 3.0;
  EXPECT_FALSE(check_status(st));
}

TEST_P(BadMap, IsRejectedWithItsReason) {
  OccupancyGrid m = good_map();
  GetParam().spoil(m);
  const auto r = check_map(m, InputBounds{});
  ASSERT_TRUE(r) << GetParam().name << " passed";
  EXPECT_EQ(r->reason, GetParam().reason) << r->detail;
  EXPECT_FALSE(r->detail.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Maps, BadMap,
    testing::Values(
        MapCase{"no_id", [](OccupancyGrid& m) { m.map_id.clear(); }, "map.id"},
        MapCase{"nanoseconds", [](OccupancyGrid& m) { m.header.stamp.nanosec = 2'000'000'000U; },
                "map.stamp"},
        MapCase{"fine_resolution", [](OccupancyGrid& m) { m.resolution = 1e-4; }, "map.resolution"},
        MapCase{"coarse_resolution", [](OccupancyGrid& m) { m.resolution = 1e4; },
                "map.resolution"},
        MapCase{"nan_resolution", [](OccupancyGrid& m) { m.resolution = kNaN; }, "map.resolution"},
        MapCase{"origin_1e12", [](OccupancyGrid& m) { m.origin.x = 1e12; }, "map.origin"},
        MapCase{"nan_heading", [](OccupancyGrid& m) { m.origin.theta = kNaN; }, "map.origin"},
        // Within the extent at its origin, but its far corner is not.
        MapCase{"reaching_out",
                [](OccupancyGrid& m) {
                  m.origin.x = 9999.0;
                  m.resolution = 1.0;
                },
                "map.origin"},
        MapCase{"cells_missing", [](OccupancyGrid& m) { m.data.pop_back(); }, "map.size"},
        MapCase{"zero_width",
                [](OccupancyGrid& m) {
                  m.width = 0;
                  m.data.clear();
                },
                "map.size"},
        // 4e9 cells claimed: refused before anything is allocated for them.
        MapCase{"huge",
                [](OccupancyGrid& m) {
                  m.width = 65536;
                  m.height = 65536;
                },
                "map.size"},
        MapCase{"cell_value", [](OccupancyGrid& m) { m.data[7] = -100; }, "map.values"}),
    [](const testing::TestParamInfo<MapCase>& i) { return std::string(i.param.name); });

TEST(MessageChecks, AMapBeyondMaxMapCellsIsRejectedThoughConsistent) {
  InputBounds b;
  b.max_map_cells = 199;
  EXPECT_EQ(reason(check_map(good_map(), b)), "map.size");
  b.max_map_cells = 200;
  EXPECT_FALSE(check_map(good_map(), b));
}

struct ScanCase {
  const char* name;
  std::function<void(LaserScan&)> spoil;
  const char* reason;
};

class BadScan : public testing::TestWithParam<ScanCase> {};

TEST_P(BadScan, IsRejectedWithItsReason) {
  LaserScan s = good_scan();
  GetParam().spoil(s);
  const auto r = check_scan(s, InputBounds{});
  ASSERT_TRUE(r) << GetParam().name << " passed";
  EXPECT_EQ(r->reason, GetParam().reason) << r->detail;
}

INSTANTIATE_TEST_SUITE_P(
    Scans, BadScan,
    testing::Values(
        ScanCase{"no_id", [](LaserScan& s) { s.sensor_id.clear(); }, "scan.id"},
        ScanCase{"no_ranges", [](LaserScan& s) { s.ranges.clear(); }, "scan.beams"},
        ScanCase{"too_many", [](LaserScan& s) { s.ranges.assign(20000, 1.0F); }, "scan.beams"},
        ScanCase{"nan_increment",
                 [](LaserScan& s) { s.angle_increment = std::numeric_limits<float>::quiet_NaN(); },
                 "scan.angles"},
        ScanCase{"zero_increment", [](LaserScan& s) { s.angle_increment = 0.0F; }, "scan.angles"},
        // 400 beams of 0.02 rad: 8 rad, more than a turn.
        ScanCase{"beyond_a_turn", [](LaserScan& s) { s.angle_increment = 0.02F; }, "scan.angles"},
        ScanCase{"negative_time", [](LaserScan& s) { s.time_increment = -1e-4F; }, "scan.timing"},
        // 400 beams of 10 ms: 4 s for one scan; a scan waiting for odometry would wait that.
        ScanCase{"slow", [](LaserScan& s) { s.time_increment = 0.01F; }, "scan.timing"},
        ScanCase{"limits", [](LaserScan& s) { s.range_max = 0.01F; }, "scan.range_limits"},
        ScanCase{"nan_range",
                 [](LaserScan& s) { s.ranges[5] = std::numeric_limits<float>::quiet_NaN(); },
                 "scan.ranges"},
        ScanCase{"negative_range", [](LaserScan& s) { s.ranges[5] = -0.5F; }, "scan.ranges"},
        ScanCase{"far_range", [](LaserScan& s) { s.ranges[5] = 1e6F; }, "scan.ranges"},
        ScanCase{"intensities", [](LaserScan& s) { s.intensities.assign(3, 1.0F); },
                 "scan.intensities"}),
    [](const testing::TestParamInfo<ScanCase>& i) { return std::string(i.param.name); });

TEST(MessageChecks, TheDevicesInvalidReadingsBecomeNoReadingAndThenPass) {
  LaserScan s = good_scan();
  s.ranges[5] = std::numeric_limits<float>::quiet_NaN();
  s.ranges[6] = -0.5F;
  ASSERT_TRUE(check_scan(s, InputBounds{}));
  EXPECT_EQ(mark_invalid_beams(s), 2U);
  EXPECT_EQ(s.ranges[5], -kInf);
  EXPECT_EQ(s.ranges[6], -kInf);
  EXPECT_EQ(s.ranges[0], kInf);  // untouched
  EXPECT_EQ(s.ranges[7], 2.0F);  // untouched
  EXPECT_FALSE(check_scan(s, InputBounds{}));
  EXPECT_EQ(mark_invalid_beams(s), 0U);
}

TEST(MessageChecks, OdometryEstimatesMotionAndStatus) {
  const InputBounds b;
  Odometry o;
  o.robot_id = "robot";
  o.pose.pose = {1e12, 0.0, 0.0};
  EXPECT_EQ(reason(check_odometry(o, b)), "odometry.pose");
  o.pose.pose = {0.0, kNaN, 0.0};
  EXPECT_EQ(reason(check_odometry(o, b)), "odometry.pose");
  o.pose.pose = {};
  o.twist.omega = kNaN;
  EXPECT_EQ(reason(check_odometry(o, b)), "odometry.twist");
  o.twist.omega = 0.0;
  o.robot_id.clear();
  EXPECT_EQ(reason(check_odometry(o, b)), "odometry.id");

  SensorPoseEstimate e;
  e.sensor_id = "s0";
  e.pose.pose.theta = std::numeric_limits<double>::infinity();
  EXPECT_EQ(reason(check_estimate(e, b)), "estimate.pose");
  e.pose.pose.theta = 0.0;
  e.overlap = 1.5;
  EXPECT_EQ(reason(check_estimate(e, b)), "estimate.scores");

  MotionEvent m;
  m.sensor_id = "s0";
  m.points = {{1.0, 2.0}};
  m.point_count = 7;
  EXPECT_EQ(reason(check_motion(m, b)), "motion.points");
  m.point_count = 1;
  m.centroid.x = kNaN;
  EXPECT_EQ(reason(check_motion(m, b)), "motion.points");

  NodeStatus st;
  st.node_id = "s0";
  st.uptime_s = -1.0;
  EXPECT_EQ(reason(check_status(st)), "status.uptime");
  st.node_id.clear();
  EXPECT_EQ(reason(check_status(st)), "status.id");
}

RobotGraph good_graph() {
  RobotGraph g;
  g.robot_id = "robot";
  g.header.frame_id = "map";
  g.nodes = {{{0.0, 0.0, 0.0}, 1, true}, {{1.0, 0.5, 0.2}, 2, false}, {{2.0, 1.0, -3.1}, 1, false}};
  GraphEdge e;
  e.from = 0;
  e.to = 1;
  e.measured = {1.0, 0.5, 0.2};
  e.information = {400.0, 1.0, 0.0, 1.0, 400.0, 0.0, 0.0, 0.0, 900.0};
  g.edges.push_back(e);
  e.from = 1;
  e.to = 2;
  e.loss = 2;
  e.loss_scale = 5.0;
  e.active = false;
  g.edges.push_back(e);
  g.submap_nodes = {1};
  return g;
}

struct GraphCase {
  const char* name;
  std::function<void(RobotGraph&)> spoil;
  const char* reason;
};

class BadGraph : public testing::TestWithParam<GraphCase> {};

TEST(GraphChecks, AWellFormedGraphPasses) {
  const InputBounds b;
  EXPECT_FALSE(check_graph(good_graph(), b)) << reason(check_graph(good_graph(), b));
  RobotGraph empty;  // a back end before its first scan
  empty.robot_id = "robot";
  EXPECT_FALSE(check_graph(empty, b));
  // Rounding in a computed information matrix passes, as PoseGraph::add_edge lets it.
  RobotGraph rounded = good_graph();
  rounded.edges[0].information[1] = 1.0 + 1e-13;
  EXPECT_FALSE(check_graph(rounded, b));
}

TEST_P(BadGraph, IsRejectedWithItsReason) {
  RobotGraph g = good_graph();
  GetParam().spoil(g);
  EXPECT_EQ(reason(check_graph(g, InputBounds{})), GetParam().reason);
}

INSTANTIATE_TEST_SUITE_P(
    Fields, BadGraph,
    testing::Values(
        GraphCase{"no_id", [](RobotGraph& g) { g.robot_id.clear(); }, "graph.id"},
        GraphCase{"stamp", [](RobotGraph& g) { g.header.stamp.nanosec = 1'000'000'000U; },
                  "graph.stamp"},
        GraphCase{"node_nan", [](RobotGraph& g) { g.nodes[1].pose.theta = kNaN; }, "graph.nodes"},
        GraphCase{"node_far", [](RobotGraph& g) { g.nodes[2].pose.y = -2e4; }, "graph.nodes"},
        GraphCase{"edge_to_unknown", [](RobotGraph& g) { g.edges[1].to = 3; }, "graph.edges"},
        GraphCase{"edge_from_unknown", [](RobotGraph& g) { g.edges[0].from = 1'000'000; },
                  "graph.edges"},
        GraphCase{"self_edge", [](RobotGraph& g) { g.edges[0].to = 0; }, "graph.edges"},
        GraphCase{
            "measured_inf",
            [](RobotGraph& g) { g.edges[0].measured.x = std::numeric_limits<double>::infinity(); },
            "graph.edges"},
        GraphCase{"information_nan", [](RobotGraph& g) { g.edges[1].information[4] = kNaN; },
                  "graph.information"},
        GraphCase{"information_asymmetric", [](RobotGraph& g) { g.edges[0].information[3] = 2.0; },
                  "graph.information"},
        GraphCase{"information_negative_diagonal",
                  [](RobotGraph& g) { g.edges[0].information[8] = -1.0; }, "graph.information"},
        GraphCase{"loss_kind", [](RobotGraph& g) { g.edges[0].loss = 3; }, "graph.loss"},
        GraphCase{"loss_scale_zero", [](RobotGraph& g) { g.edges[1].loss_scale = 0.0; },
                  "graph.loss"},
        GraphCase{"loss_scale_nan", [](RobotGraph& g) { g.edges[0].loss_scale = kNaN; },
                  "graph.loss"},
        GraphCase{"submap_unknown", [](RobotGraph& g) { g.submap_nodes.push_back(3); },
                  "graph.submaps"},
        GraphCase{"submaps_more_than_nodes",
                  [](RobotGraph& g) {
                    g.submap_nodes = {0, 1, 2, 1};
                  },
                  "graph.submaps"}),
    [](const testing::TestParamInfo<GraphCase>& i) { return std::string(i.param.name); });

TEST(GraphChecks, SizeIsBoundedByMaxGraphNodes) {
  InputBounds b;
  b.max_graph_nodes = 3;
  EXPECT_FALSE(check_graph(good_graph(), b));
  b.max_graph_nodes = 2;
  EXPECT_EQ(reason(check_graph(good_graph(), b)), "graph.size");
  // Ten edges per node allowed: 3 nodes, 31 edges is too many even with max_graph_nodes 3.
  b.max_graph_nodes = 3;
  RobotGraph many = good_graph();
  many.edges.resize(31, many.edges[0]);
  EXPECT_EQ(reason(check_graph(many, b)), "graph.size");
  many.edges.resize(30);
  EXPECT_FALSE(check_graph(many, b));
}

TEST(InputSection, ReadsItsKeysAndRejectsBadOnesNamingTheKey) {
  const auto root = config::ConfigNode::load_string(
      "input:\n  max_speed: 2.5\n  world_extent: 500\n  max_beams: 1081\n"
      "  max_graph_nodes: 5000\n",
      "test.yaml");
  const InputBounds b = read_input_section(root);
  EXPECT_EQ(b.max_graph_nodes, 5000U);
  EXPECT_EQ(b.max_speed, 2.5);
  EXPECT_EQ(b.world_extent, 500.0);
  EXPECT_EQ(b.max_beams, 1081U);
  EXPECT_EQ(b.max_turn_rate, InputBounds{}.max_turn_rate);
  root.reject_unknown();

  const auto bad = config::ConfigNode::load_string("input:\n  max_speed: -1\n", "bad.yaml");
  try {
    read_input_section(bad);
    FAIL() << "a negative max_speed was taken";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("input.max_speed"), std::string::npos) << e.what();
  }
  const auto no_graph =
      config::ConfigNode::load_string("input:\n  max_graph_nodes: 0\n", "graph.yaml");
  EXPECT_THROW(read_input_section(no_graph), config::ConfigError);
  const auto order = config::ConfigNode::load_string(
      "input:\n  min_resolution: 0.5\n  max_resolution: 0.1\n", "order.yaml");
  EXPECT_THROW(read_input_section(order), config::ConfigError);
  const auto unknown = config::ConfigNode::load_string("input:\n  max_sped: 2\n", "typo.yaml");
  read_input_section(unknown);
  EXPECT_THROW(unknown.reject_unknown(), config::ConfigError);
}

}  // namespace
}  // namespace sensornet::validation

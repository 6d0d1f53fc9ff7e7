// RobotCore, the logic the live node and the run over recordings share: a scan waits until
// odometry covers its last beam, one that odometry can no longer place is dropped and
// counted, odometry of another robot is ignored, the pose and the status come at the live
// rates of the caller's clock, and the map and the path on the scans' clock, whatever the
// pace.

#include "sensornet/robot_node/robot_core.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "sensornet/validation/message_checks.hpp"

namespace sensornet::robot_node {
namespace {

RobotNodeOptions small_options() {
  RobotNodeOptions o;
  o.slam.particles = 2;
  o.slam.threads = 1;
  return o;
}

Odometry odom_at(double t, double x, const std::string& robot = "robot") {
  Odometry o;
  o.header.stamp = Time::from_seconds(t);
  o.robot_id = robot;
  o.pose.pose = {x, 0.0, 0.0};
  return o;
}

// Ten beams spread over 0.1 s (time_increment 0.01 s) at walls 2 m away.
LaserScan scan_at(double t) {
  LaserScan s;
  s.header.stamp = Time::from_seconds(t);
  s.sensor_id = "robot";
  s.angle_min = -0.5F;
  s.angle_increment = 0.1F;
  s.time_increment = 0.01F;
  s.range_min = 0.1F;
  s.range_max = 10.0F;
  s.ranges.assign(10, 2.0F);
  return s;
}

TEST(RobotCore, AScanWaitsForOdometryCoveringItsLastBeam) {
  RobotCore core(small_options(), "test", 0.0);
  core.on_odometry(odom_at(0.0, 0.0));
  core.on_scan(scan_at(0.0));
  core.on_odometry(odom_at(0.05, 0.01));
  core.tick(0.05, Time::from_seconds(0.05));
  EXPECT_EQ(core.pipeline().stats().scans, 0U);  // its last beam is at 0.1 s
  core.on_odometry(odom_at(0.1, 0.02));
  core.tick(0.1, Time::from_seconds(0.1));
  EXPECT_EQ(core.pipeline().stats().scans, 1U);
  EXPECT_EQ(core.scans_dropped(), 0U);
}

TEST(RobotCore, AScanOdometryCannotPlaceIsDroppedAndCounted) {
  RobotCore core(small_options(), "test", 0.0);
  core.on_odometry(odom_at(5.0, 0.0));
  core.on_odometry(odom_at(5.1, 0.01));
  core.on_scan(scan_at(1.0));  // before the odometry held
  core.tick(0.0, Time::from_seconds(5.1));
  EXPECT_EQ(core.pipeline().stats().scans, 0U);
  EXPECT_EQ(core.scans_dropped(), 1U);
}

TEST(RobotCore, OdometryOfAnotherRobotIsIgnored) {
  RobotCore core(small_options(), "test", 0.0);
  core.on_odometry(odom_at(0.0, 0.0, "other"));
  core.on_odometry(odom_at(0.2, 0.0, "other"));
  core.on_scan(scan_at(0.0));
  core.tick(0.2, Time::from_seconds(0.2));
  EXPECT_EQ(core.pipeline().stats().scans, 0U);  // still waiting for its own odometry
}

TEST(RobotCore, PublishesAtTheLiveRatesOfTheCallersClock) {
  RobotNodeOptions o = small_options();
  o.live.pose_rate_hz = 10.0;
  o.live.status_rate_hz = 2.0;
  RobotCore core(o, "test", 100.0);
  core.on_odometry(odom_at(0.0, 0.0));
  core.on_scan(scan_at(0.0));
  core.on_odometry(odom_at(0.2, 0.0));
  int poses = 0, paths = 0, maps = 0, statuses = 0;
  for (int k = 0; k <= 295; ++k) {  // 2.95 s of the caller's clock, which starts at 100 s
    const double now = 100.0 + 0.01 * k;
    const RobotOutputs out = core.tick(now, Time::from_seconds(now));
    poses += out.pose.has_value();
    paths += out.trajectory.has_value();
    maps += out.map.has_value();
    if (out.status) {
      ++statuses;
      EXPECT_EQ(out.status->vendor, "test");
      EXPECT_NEAR(out.status->uptime_s, now - 100.0, 1e-9);
      EXPECT_EQ(out.status->header.stamp, Time::from_seconds(now));
    }
  }
  EXPECT_NEAR(poses, 30, 1);
  EXPECT_EQ(statuses, 6);
  // One filter step: the path and the map once, not again until another step.
  EXPECT_EQ(paths, 1);
  EXPECT_EQ(maps, 1);
  EXPECT_EQ(core.maps_published(), 1U);
  const RobotOutputs last = core.finish(103.5, Time::from_seconds(103.5));
  EXPECT_TRUE(last.pose && last.trajectory && last.map && last.status);
  EXPECT_EQ(last.map->map_id, "robot");
  EXPECT_EQ(last.trajectory->poses.size(), 1U);
}

// A robot driving 0.5 m/s for 6 s, a scan every 0.1 s, odometry every 0.05 s.
struct Drive {
  std::vector<Odometry> odometry;
  std::vector<LaserScan> scans;
};
Drive drive() {
  Drive d;
  for (int k = 0; k <= 130; ++k) d.odometry.push_back(odom_at(0.05 * k, 0.025 * k));
  for (int k = 0; k < 60; ++k) d.scans.push_back(scan_at(0.1 * k));
  return d;
}

class RobotCoreOnTheScansClock : public ::testing::TestWithParam<bool> {};

// The front end (a filter step every 0.5 m) and the back end (a graph node every 0.2 m, a
// new answer to publish at each) alike.
TEST_P(RobotCoreOnTheScansClock, PublishesTheMapAndThePathWhateverThePace) {
  RobotNodeOptions o = small_options();
  o.backend.enabled = GetParam();
  o.live.map_rate_hz = 1.0;
  o.live.trajectory_rate_hz = 2.0;
  const Drive d = drive();
  struct Published {
    std::vector<std::vector<int8_t>> maps;
    std::vector<std::size_t> paths;  // poses in each
  };
  auto take = [](Published& p, const RobotOutputs& out) {
    if (out.map) p.maps.push_back(out.map->data);
    if (out.trajectory) p.paths.push_back(out.trajectory->poses.size());
  };
  // Live: each scan once odometry covers it, the caller's clock keeping time with the stamps.
  Published live;
  {
    RobotCore core(o, "test", 0.0);
    std::size_t next_odom = 0;
    for (const LaserScan& s : d.scans) {
      const double t = s.header.stamp.seconds();
      while (next_odom < d.odometry.size() &&
             d.odometry[next_odom].header.stamp.seconds() <= t + 0.15)
        core.on_odometry(d.odometry[next_odom++]);
      core.on_scan(s);
      take(live, core.tick(t + 0.15, Time::from_seconds(t + 0.15), 4));
    }
  }
  // A backlog: everything at once, worked off 4 scans per pass within 0.1 s of the
  // caller's clock (a replay far faster than the node).
  Published backlog;
  {
    RobotCore core(o, "test", 0.0);
    for (const Odometry& m : d.odometry) core.on_odometry(m);
    for (const LaserScan& s : d.scans) core.on_scan(s);
    for (int pass = 0; core.pending_scans() > 0 && pass < 100; ++pass)
      take(backlog, core.tick(0.001 * pass, Time::from_seconds(0.001 * pass), 4));
    EXPECT_EQ(core.pending_scans(), 0U);
  }
  // 6 s of scans: a map per second at most; the filter steps every 0.5 m (once a second
  // here), and the path, due twice a second, comes with each step (the back end's nodes
  // come more often: a path twice a second).
  EXPECT_GE(live.maps.size(), 5U);
  EXPECT_LE(live.maps.size(), 6U);
  EXPECT_GE(live.paths.size(), live.maps.size());
  EXPECT_EQ(backlog.maps, live.maps);  // the same maps, cell for cell
  EXPECT_EQ(backlog.paths, live.paths);
}

uint64_t counter(const NodeStatus& st, const std::string& name) {
  for (const Counter& c : st.counters)
    if (c.name == name) return c.value;
  return 0;
}

// Issue 17's hostile recordings: a 0.4 s odometry glitch to x = 10 km once exhausted memory
// (the map grew to cover it), x = 1e12 left the pose stuck there, NaN gave NaN poses. Now
// each sample is rejected, counted per reason, and the drive is mapped as without them.
TEST_P(RobotCoreOnTheScansClock, GlitchingOdometryIsRejectedAndTheDriveMappedAsWithout) {
  RobotNodeOptions o = small_options();
  o.backend.enabled = GetParam();
  const Drive d = drive();
  const auto run = [&](bool glitches) {
    RobotCore core(o, "test", 0.0);
    for (Odometry m : d.odometry) {
      const double t = m.header.stamp.seconds();
      if (glitches && t >= 2.0 && t < 2.4) m.pose.pose.x = 10000.0;       // 8 samples
      if (glitches && t >= 3.0 && t < 3.1) m.pose.pose.x = 1e12;          // 2
      if (glitches && t >= 4.0 && t < 4.1) m.pose.pose.y = std::nan("");  // 2
      core.on_odometry(m);
    }
    LaserScan bad = scan_at(1.05);
    bad.ranges[3] = std::nanf("");
    if (glitches) core.on_scan(bad);
    for (const LaserScan& s : d.scans) core.on_scan(s);
    const RobotOutputs out = core.finish(10.0, Time::from_seconds(10.0));
    return std::make_pair(out, core.pipeline().trajectory());
  };
  const auto [clean, clean_path] = run(false);
  const auto [hostile, hostile_path] = run(true);
  ASSERT_TRUE(hostile.status && hostile.map);
  const NodeStatus& st = *hostile.status;
  EXPECT_EQ(counter(st, "rejected.odometry.step"), 8U);
  EXPECT_EQ(counter(st, "rejected.odometry.pose"), 4U);
  EXPECT_EQ(counter(st, "rejected.scan.ranges"), 1U);
  EXPECT_EQ(counter(st, "rejected_inputs"), 13U);
  EXPECT_EQ(counter(st, "odometry_resets"), 0U);
  EXPECT_EQ(st.health, HealthLevel::kWarn);
  EXPECT_NE(st.last_error.find("scan from 'robot'"), std::string::npos) << st.last_error;
  EXPECT_EQ(counter(*clean.status, "rejected_inputs"), 0U);
  // The same path to the micrometre (the glitches' gaps are bridged by interpolation of the
  // samples either side, which lie on the same straight drive) and a map no larger.
  ASSERT_EQ(hostile_path.size(), clean_path.size());
  for (std::size_t i = 0; i < clean_path.size(); ++i) {
    EXPECT_NEAR(hostile_path[i].pose.x, clean_path[i].pose.x, 1e-6) << i;
    EXPECT_NEAR(hostile_path[i].pose.y, clean_path[i].pose.y, 1e-6) << i;
  }
  EXPECT_EQ(hostile.map->width, clean.map->width);
  EXPECT_EQ(hostile.map->height, clean.map->height);
}

// With the back end on: each finished submap once (keyed and framed by its node), and the
// pose graph at most every publish.graph_period of the scans' stamps, listing the submaps
// sent with or before it; the final one (finish()) lists them all and passes the checks
// fusion_server's input boundary applies.
TEST(RobotCoreGraph, PublishesEachFinishedSubmapOnceAndTheGraphThatListsThem) {
  RobotNodeOptions o = small_options();
  o.backend.options.submap_travel = 0.5;  // a submap every 0.5 m: several finish in 3 m
  o.backend.options.background = false;
  o.publish.graph_period = 1.0;
  const Drive d = drive();
  RobotCore core(o, "test", 0.0);
  std::vector<OccupancyGrid> submaps;
  std::vector<RobotGraph> graphs;
  auto take = [&](RobotOutputs out) {
    for (auto& g : out.submaps) submaps.push_back(std::move(g));
    if (out.graph) graphs.push_back(std::move(*out.graph));
  };
  std::size_t next_odom = 0;
  for (const LaserScan& s : d.scans) {
    const double t = s.header.stamp.seconds();
    while (next_odom < d.odometry.size() &&
           d.odometry[next_odom].header.stamp.seconds() <= t + 0.15)
      core.on_odometry(d.odometry[next_odom++]);
    core.on_scan(s);
    take(core.tick(t + 0.15, Time::from_seconds(t + 0.15), 4));
    // Every graph lists exactly the submaps sent so far.
    if (!graphs.empty()) {
      EXPECT_LE(graphs.back().submap_nodes.size(), submaps.size());
    }
  }
  const std::size_t live_graphs = graphs.size();
  take(core.finish(10.0, Time::from_seconds(10.0)));
  const backend::SubmapBackend& back = *core.pipeline().back_end();
  ASSERT_GE(back.finished_submap_count(), 3U);
  ASSERT_EQ(submaps.size(), back.finished_submap_count());
  ASSERT_GE(live_graphs, 2U);
  ASSERT_EQ(graphs.size(), live_graphs + 1);
  for (std::size_t i = 1; i < live_graphs; ++i) {
    EXPECT_GE(graphs[i].header.stamp.seconds() - graphs[i - 1].header.stamp.seconds(), 1.0 - 1e-6);
  }
  const RobotGraph& last = graphs.back();
  EXPECT_EQ(last.robot_id, "robot");
  EXPECT_EQ(last.header.frame_id, "map");
  EXPECT_EQ(last.revision, back.stats().optimizations);
  EXPECT_EQ(last.nodes.size(), back.graph().nodes());
  EXPECT_EQ(last.edges.size(), back.graph().edges());
  EXPECT_FALSE(validation::check_graph(last, o.input));
  ASSERT_EQ(last.submap_nodes.size(), submaps.size());
  for (std::size_t i = 0; i < submaps.size(); ++i) {
    const uint32_t node = last.submap_nodes[i];
    EXPECT_EQ(node, back.submap_node(i));
    EXPECT_EQ(last.nodes[node].kind, backend::SubmapBackend::kSubmapNode);
    const std::string id = "robot/submap/" + std::to_string(node);
    EXPECT_EQ(submaps[i].map_id, id);
    EXPECT_EQ(submaps[i].header.frame_id, id);
    EXPECT_EQ(submaps[i].data, back.submap_grid(i).data);
    EXPECT_FALSE(validation::check_map(submaps[i], o.input));
  }
  // Nothing more to send: the submaps went once, the graph is up to date.
  const RobotOutputs again = core.tick(11.0, Time::from_seconds(11.0));
  EXPECT_TRUE(again.submaps.empty());
  EXPECT_FALSE(again.graph);
}

TEST(RobotCoreGraph, NothingOfTheGraphWithTheBackEndOff) {
  RobotNodeOptions o = small_options();
  o.backend.enabled = false;
  const Drive d = drive();
  RobotCore core(o, "test", 0.0);
  for (const Odometry& m : d.odometry) core.on_odometry(m);
  for (const LaserScan& s : d.scans) core.on_scan(s);
  const RobotOutputs out = core.finish(10.0, Time::from_seconds(10.0));
  EXPECT_TRUE(out.map);
  EXPECT_TRUE(out.submaps.empty());
  EXPECT_FALSE(out.graph);
}

INSTANTIATE_TEST_SUITE_P(FrontAndBackEnd, RobotCoreOnTheScansClock, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? "BackEnd" : "FrontEnd";
                         });

}  // namespace
}  // namespace sensornet::robot_node

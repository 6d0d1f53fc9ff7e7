// Global search (branch-and-bound correlative matching) of simulated URG-04LX local
// maps against the Intel lab map, with no initial guess; the bound property of the
// precomputation pyramid; windows; ambiguity in a featureless corridor.

#include "sensornet/registration/global_search.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "intel_sensor_fixtures.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/sensor_node/local_mapper.hpp"
#include "sensornet/sim/simulated_lidar.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::registration {
namespace {

using fusion::testing::intel;
using fusion::testing::trajectory_poses;
constexpr double kDeg = M_PI / 180.0;

const GlobalSearcher& searcher() {
  static const GlobalSearcher s = [] {
    const auto t0 = std::chrono::steady_clock::now();
    GlobalSearcher g(intel());
    std::printf("precomputation (%ux%u cells at %.2f m, both stages): %.1f ms\n", intel().width,
                intel().height, intel().resolution,
                1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return g;
  }();
  return s;
}

OccupancyGrid local_map(const OccupancyGrid& world_grid, const Pose2D& pose, uint64_t seed,
                        int scans = 30) {
  auto world = std::make_shared<sim::World>(world_grid);
  sim::SimulatedLidar lidar(world, sim::DeviceModel::urg_04lx_ug01(), seed, {.sensor_id = "s"});
  sensor_node::LocalMapperOptions o;
  o.sensor_id = "s";
  sensor_node::LocalMapper mapper(o);
  for (int i = 0; i < scans; ++i)
    mapper.process(lidar.scan_at(pose, Time::from_seconds(100 + 0.1 * i)));
  return mapper.map_message(Time{});
}

bool close(const Pose2D& a, const Pose2D& b, double d = 0.1, double t = 2.0 * kDeg) {
  return std::hypot(a.x - b.x, a.y - b.y) <= d &&
         std::abs(geometry::wrap_angle(a.theta - b.theta)) <= t;
}

TEST(GlobalSearch, FindsSimulatedSensorsInTheIntelLabWithNoGuess) {
  const std::vector<Pose2D> poses = trajectory_poses(20);
  int good = 0;
  int unambiguous = 0;
  int wrong_but_unambiguous = 0;
  double total = 0.0;
  double worst = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Pose2D truth = poses[i];
    const OccupancyGrid map = local_map(intel(), truth, 11 + i);
    const GlobalSearchResult r = searcher().search(map);
    const double e = std::hypot(r.pose.x - truth.x, r.pose.y - truth.y);
    const double et = geometry::wrap_angle(r.pose.theta - truth.theta) / kDeg;
    const bool ok = r.found && close(r.pose, truth);
    good += ok;
    const bool clear = r.has_second ? r.second_score < 0.85 * r.score : r.found;
    unambiguous += ok && clear;
    wrong_but_unambiguous += !ok && clear;
    total += r.stats.seconds;
    worst = std::max(worst, r.stats.seconds);
    std::printf(
        "pose %zu truth (%.2f, %.2f, %.1f deg): found (%.2f, %.2f, %.1f) err %.3f m %.2f deg "
        "score %.3f second %.3f at (%.2f, %.2f, %.1f) | %zu pts %zu headings %zu roots %zu "
        "nodes %zu leaves %.1f ms %s\n",
        i, truth.x, truth.y, truth.theta / kDeg, r.pose.x, r.pose.y, r.pose.theta / kDeg, e, et,
        r.score, r.second_score, r.second_pose.x, r.second_pose.y, r.second_pose.theta / kDeg,
        r.stats.points, r.stats.headings, r.stats.root_nodes, r.stats.nodes_scored,
        r.stats.leaves_scored, 1e3 * r.stats.seconds, ok ? "OK" : "WRONG");
  }
  std::printf(
      "%d of %zu within 0.1 m and 2 deg, %d of them unambiguous; mean %.1f ms, worst %.1f ms\n",
      good, poses.size(), unambiguous, 1e3 * total / static_cast<double>(poses.size()),
      1e3 * worst);
  EXPECT_GE(good, 18);
  EXPECT_GE(unambiguous, 16);
  // The safety property upstream relies on: a wrong answer is flagged as ambiguous
  // (its second solution scores at least 85 % of it).
  EXPECT_EQ(wrong_but_unambiguous, 0);
}

// A straight 30 m corridor, 2 m wide, no doors: seen from its middle by a 5.6 m lidar,
// every place along it (and both directions) looks the same.
OccupancyGrid corridor_world() {
  OccupancyGrid g;
  g.resolution = 0.05;
  g.width = 700;   // 35 m
  g.height = 100;  // 5 m
  g.origin = {0.0, 0.0, 0.0};
  g.data.assign(std::size_t{g.width} * g.height, OccupancyGrid::kUnknown);
  for (uint32_t y = 40; y <= 80; ++y) {
    for (uint32_t x = 50; x < 650; ++x) {
      const bool wall = y <= 41 || y >= 79;
      g.data[std::size_t{y} * g.width + x] = wall ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
    }
  }
  return g;
}

TEST(GlobalSearch, ReportsTheAmbiguityOfAFeaturelessCorridor) {
  const OccupancyGrid world = corridor_world();
  const Pose2D truth{17.5, 3.0, 0.0};
  const OccupancyGrid map = local_map(world, truth, 5);
  const GlobalSearcher s(world);
  const GlobalSearchResult r = s.search(map);
  std::printf("corridor: best (%.2f, %.2f, %.1f) %.3f, second (%.2f, %.2f, %.1f) %.3f, %.1f ms\n",
              r.pose.x, r.pose.y, r.pose.theta / kDeg, r.score, r.second_pose.x, r.second_pose.y,
              r.second_pose.theta / kDeg, r.second_score, 1e3 * r.stats.seconds);
  ASSERT_TRUE(r.found);
  ASSERT_TRUE(r.has_second);
  EXPECT_GE(r.second_score, 0.95 * r.score) << "the corridor is ambiguous";
  // Whatever was chosen lies along the corridor axis, parallel to it.
  EXPECT_NEAR(r.pose.y, truth.y, 0.1);
  EXPECT_NEAR(std::abs(std::sin(r.pose.theta)), 0.0, std::sin(2.0 * kDeg));
}

TEST(GlobalSearch, AGuessWithAWindowGivesTheSameAnswerWithFewerNodes) {
  const std::vector<Pose2D> poses = trajectory_poses(10);
  int compared = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const Pose2D truth = poses[i];
    const OccupancyGrid map = local_map(intel(), truth, 11 + i);
    const GlobalSearchResult full = searcher().search(map);
    if (!close(full.pose, truth)) continue;
    SearchWindow w;
    w.center = {truth.x + 0.3, truth.y - 0.2, truth.theta + 4.0 * kDeg};
    w.x_half = 1.0;
    w.y_half = 1.0;
    w.theta_half = 10.0 * kDeg;
    const GlobalSearchResult win = searcher().search(map, w);
    std::printf(
        "pose %zu: no guess %zu nodes scored (%zu expanded) %.1f ms; window %zu (%zu) %.1f ms\n", i,
        full.stats.nodes_scored, full.stats.nodes_expanded, 1e3 * full.stats.seconds,
        win.stats.nodes_scored, win.stats.nodes_expanded, 1e3 * win.stats.seconds);
    ASSERT_TRUE(win.found);
    EXPECT_TRUE(close(win.pose, full.pose, 0.051, 1.01 * full.stats.angular_step))
        << win.pose.x << " " << win.pose.y << " " << win.pose.theta;
    EXPECT_TRUE(close(win.pose, truth));
    EXPECT_LT(win.stats.nodes_scored, full.stats.nodes_scored / 10);
    EXPECT_LT(win.stats.nodes_expanded, full.stats.nodes_expanded);
    ++compared;
  }
  EXPECT_GE(compared, 2);
}

// The heading partitions make the answer; threads only run them: any thread count gives
// the same bits (pose, score, second, node counts).
TEST(GlobalSearch, ResultsAreBitIdenticalForAnyThreadCount) {
  const std::vector<Pose2D> poses = trajectory_poses(10);
  for (const int partitions : {2, 3}) {
    std::vector<GlobalSearcher> searchers;
    for (const int threads : {1, 2, 3, 0}) {
      GlobalSearchOptions o;
      o.partitions = partitions;
      o.threads = threads;
      searchers.emplace_back(intel(), o);
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const OccupancyGrid map = local_map(intel(), poses[i], 11 + i);
      const GlobalSearchResult a = searchers[0].search(map);
      EXPECT_TRUE(close(a.pose, poses[i]));
      for (std::size_t k = 1; k < searchers.size(); ++k) {
        const GlobalSearchResult b = searchers[k].search(map);
        EXPECT_EQ(a.found, b.found);
        EXPECT_EQ(a.pose.x, b.pose.x);
        EXPECT_EQ(a.pose.y, b.pose.y);
        EXPECT_EQ(a.pose.theta, b.pose.theta);
        EXPECT_EQ(a.score, b.score);
        EXPECT_EQ(a.has_second, b.has_second);
        EXPECT_EQ(a.second_pose.x, b.second_pose.x);
        EXPECT_EQ(a.second_pose.y, b.second_pose.y);
        EXPECT_EQ(a.second_pose.theta, b.second_pose.theta);
        EXPECT_EQ(a.second_score, b.second_score);
        EXPECT_EQ(a.stats.nodes_scored, b.stats.nodes_scored);
        EXPECT_EQ(a.stats.leaves_scored, b.stats.leaves_scored);
      }
    }
  }
}

TEST(GlobalSearch, WindowOnlyNarrowsTheSearch) {
  const std::vector<Pose2D> poses = trajectory_poses(10);
  const OccupancyGrid map = local_map(intel(), poses[0], 11);
  // A window far from the truth cannot find it.
  SearchWindow w;
  w.center = {poses[0].x + 5.0, poses[0].y + 5.0, poses[0].theta};
  w.x_half = 0.5;
  w.y_half = 0.5;
  w.theta_half = 5.0 * kDeg;
  const GlobalSearchResult r = searcher().search(map, w);
  if (r.found) {
    EXPECT_LE(std::abs(r.pose.x - w.center.x), 0.5);
    EXPECT_LE(std::abs(r.pose.y - w.center.y), 0.5);
    EXPECT_LE(std::abs(geometry::wrap_angle(r.pose.theta - w.center.theta)), 5.0 * kDeg);
  }
  // A tight window around the truth returns a pose inside it, near the truth.
  const SearchWindow tight{poses[0], 0.06, 0.06, 1.0 * kDeg};
  const GlobalSearchResult t = searcher().search(map, tight);
  ASSERT_TRUE(t.found);
  EXPECT_LE(std::abs(t.pose.x - poses[0].x), 0.06);
  EXPECT_LE(std::abs(t.pose.y - poses[0].y), 0.06);
  EXPECT_LE(std::abs(geometry::wrap_angle(t.pose.theta - poses[0].theta)), 1.0 * kDeg);
}

TEST(PrecomputationGrids, CoarseScoreBoundsEveryLeafBelowIt) {
  const PrecomputationGrids& g = searcher().coarse();
  const std::vector<Pose2D> poses = trajectory_poses(10);
  const std::vector<Point2D> points =
      occupied_points(local_map(intel(), poses[3], 3), searcher().options().occupied_threshold);
  ASSERT_GT(points.size(), 50U);
  std::mt19937 rng(42);
  std::uniform_int_distribution<int32_t> ux(-20, g.width() + 20);
  std::uniform_int_distribution<int32_t> uy(-20, g.height() + 20);
  std::uniform_real_distribution<double> ut(-M_PI, M_PI);
  std::uniform_int_distribution<int> ul(1, g.depth() - 1);
  int checked = 0;
  for (int n = 0; n < 300; ++n) {
    const DiscreteScan scan = g.discretize(points, ut(rng));
    const int level = ul(rng);
    const int32_t ix = ux(rng);
    const int32_t iy = uy(rng);
    const uint32_t bound = g.score(scan, ix, iy, level);
    // The fused four-node pass equals four single ones (inside the canvas or clipped).
    uint32_t four[4];
    const int32_t d = int32_t{1} << (level - 1);
    g.score4(scan, ix, iy, d, level - 1, four);
    ASSERT_EQ(four[0], g.score(scan, ix, iy, level - 1));
    ASSERT_EQ(four[1], g.score(scan, ix + d, iy, level - 1));
    ASSERT_EQ(four[2], g.score(scan, ix, iy + d, level - 1));
    ASSERT_EQ(four[3], g.score(scan, ix + d, iy + d, level - 1));
    uint32_t best_leaf = 0;
    const int32_t side = int32_t{1} << level;
    for (int32_t dy = 0; dy < side; ++dy)
      for (int32_t dx = 0; dx < side; ++dx)
        best_leaf = std::max(best_leaf, g.score(scan, ix + dx, iy + dy, 0));
    // And every intermediate level bounds the leaves as well (monotone pyramid).
    for (int l = 1; l < level; ++l) ASSERT_GE(bound, g.score(scan, ix, iy, l));
    ASSERT_GE(bound, best_leaf) << "level " << level << " at " << ix << "," << iy;
    checked += best_leaf > 0;
  }
  EXPECT_GT(checked, 50) << "most random nodes should touch walls";
}

TEST(GlobalSearchOptions, ValidationNamesTheField) {
  auto message = [](GlobalSearchOptions o) -> std::string {
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message({}), "");
  GlobalSearchOptions o;
  o.pyramid_depth = 0;
  EXPECT_NE(message(o).find("pyramid_depth"), std::string::npos);
  o = {};
  o.min_score = 1.5;
  EXPECT_NE(message(o).find("min_score"), std::string::npos);
  o = {};
  o.resolution = -1.0;
  EXPECT_NE(message(o).find("resolution"), std::string::npos);
  o = {};
  o.angular_step = -0.1;
  EXPECT_NE(message(o).find("angular_step"), std::string::npos);
  o = {};
  o.second_min_distance = -1.0;
  EXPECT_NE(message(o).find("second_min_distance"), std::string::npos);
  o = {};
  o.coarse_factor = 0;
  EXPECT_NE(message(o).find("coarse_factor"), std::string::npos);
  o = {};
  o.partitions = 0;
  EXPECT_NE(message(o).find("partitions"), std::string::npos);
  o = {};
  o.threads = -1;
  EXPECT_NE(message(o).find("threads"), std::string::npos);
  SearchWindow w;
  w.x_half = -1.0;
  EXPECT_THROW(w.validate(), std::invalid_argument);
  EXPECT_THROW(GlobalSearcher(OccupancyGrid{}), std::invalid_argument);
}

}  // namespace
}  // namespace sensornet::registration

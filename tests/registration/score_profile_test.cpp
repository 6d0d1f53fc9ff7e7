// The score profile along a direction (registration/score_profile.hpp) on synthetic maps:
// a corridor is a ridge along its axis and a peak across it; a closed room a peak every
// way; a row of door jambs a comb whose teeth count as ambiguous.

#include "sensornet/registration/score_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "sensornet/registration/icp.hpp"

namespace sensornet::registration {
namespace {

constexpr double kRes = 0.05;

// A grid of `w` x `h` m at kRes, origin (0, 0), with the given points' cells occupied.
OccupancyGrid grid_of(const std::vector<Point2D>& points, double w, double h) {
  OccupancyGrid g;
  g.resolution = kRes;
  g.width = static_cast<uint32_t>(w / kRes);
  g.height = static_cast<uint32_t>(h / kRes);
  g.data.assign(static_cast<std::size_t>(g.width) * g.height, OccupancyGrid::kFree);
  for (const Point2D& p : points) {
    const auto x = static_cast<uint32_t>(p.x / kRes);
    const auto y = static_cast<uint32_t>(p.y / kRes);
    if (x < g.width && y < g.height) {
      g.data[static_cast<std::size_t>(y) * g.width + x] = OccupancyGrid::kOccupied;
    }
  }
  return g;
}

void wall(std::vector<Point2D>& pts, Point2D a, Point2D b) {
  const double n = std::ceil(std::hypot(b.x - a.x, b.y - a.y) / (0.5 * kRes));
  for (double i = 0; i <= n; ++i)
    pts.push_back({a.x + (b.x - a.x) * i / n, a.y + (b.y - a.y) * i / n});
}

// World points within `range` of `at`, in the frame of a sensor at `at` (heading 0).
std::vector<Point2D> seen_from(const std::vector<Point2D>& world, Point2D at, double range) {
  std::vector<Point2D> out;
  for (const Point2D& p : world) {
    if (std::hypot(p.x - at.x, p.y - at.y) <= range) out.push_back({p.x - at.x, p.y - at.y});
  }
  return out;
}

// A 30 m corridor along x, 2 m wide, walls at y = 4 and y = 6.
std::vector<Point2D> corridor() {
  std::vector<Point2D> pts;
  wall(pts, {2.0, 4.0}, {32.0, 4.0});
  wall(pts, {2.0, 6.0}, {32.0, 6.0});
  return pts;
}

TEST(ScoreProfile, ACorridorIsARidgeAlongItsAxisAndAPeakAcross) {
  const auto world = corridor();
  const GlobalSearcher searcher(grid_of(world, 34.0, 10.0));
  const Point2D at{17.0, 5.0};
  const auto points = seen_from(world, at, 4.0);
  const Pose2D pose{at.x, at.y, 0.0};
  const ScoreProfile along = score_profile(searcher.fine(), points, pose, {1.0, 0.0}, 1.0);
  const ScoreProfile across = score_profile(searcher.fine(), points, pose, {0.0, 1.0}, 1.0);
  ASSERT_EQ(along.offsets.size(), 41U);
  EXPECT_DOUBLE_EQ(along.offsets[along.centre()], 0.0);
  EXPECT_GT(along.scores[along.centre()], 0.9);
  // Sliding a window of wall along the wall changes nothing.
  EXPECT_GE(ambiguous_extent(along, 0.9), 0.95);
  // Across, a blur of one cell: two cells off already loses more than a tenth.
  EXPECT_LE(ambiguous_extent(across, 0.9), 2.0 * kRes);
  // The ICP's weakest translation in that corridor is its axis.
  const IcpResult icp = icp_point_to_line(points, world, pose);
  const Point2D weak = weakest_translation(icp.normal_matrix);
  EXPECT_NEAR(std::abs(weak.x), 1.0, 1e-3);
}

TEST(ScoreProfile, AClosedRoomIsAPeakEveryWay) {
  std::vector<Point2D> world;
  wall(world, {1.0, 1.0}, {5.0, 1.0});
  wall(world, {5.0, 1.0}, {5.0, 4.0});
  wall(world, {5.0, 4.0}, {1.0, 4.0});
  wall(world, {1.0, 4.0}, {1.0, 1.0});
  const GlobalSearcher searcher(grid_of(world, 6.0, 5.0));
  const Point2D at{2.7, 2.2};
  const auto points = seen_from(world, at, 10.0);
  for (const Point2D d : {Point2D{1, 0}, Point2D{0, 1}, Point2D{1, 1}, Point2D{-0.3, 1}}) {
    const ScoreProfile p = score_profile(searcher.fine(), points, {at.x, at.y, 0.0}, d, 0.8);
    EXPECT_LE(ambiguous_extent(p, 0.9), 2.0 * kRes) << d.x << " " << d.y;
  }
}

// Jambs every 1.2 m on one wall of the corridor: the teeth of the comb are as good as the
// match itself, so the extent reaches the farthest tooth, not the edge of the peak.
TEST(ScoreProfile, ARowOfDoorsIsAmbiguousToTheFarthestDoor) {
  auto world = corridor();
  for (double x = 3.0; x < 32.0; x += 1.2) wall(world, {x, 4.0}, {x, 3.4});
  const GlobalSearcher searcher(grid_of(world, 34.0, 10.0));
  const Point2D at{17.4, 5.0};
  const auto points = seen_from(world, at, 3.0);
  const ScoreProfile p = score_profile(searcher.fine(), points, {at.x, at.y, 0.0}, {1, 0}, 1.5);
  const double extent = ambiguous_extent(p, 0.9);
  EXPECT_NEAR(extent, 1.2, 1.5 * kRes);
  // Half-way between two teeth the jambs' points miss: below the bar there.
  const std::size_t half = p.centre() + static_cast<std::size_t>(std::lround(0.6 / kRes));
  EXPECT_LT(p.scores[half], 0.9 * p.scores[p.centre()]);
}

TEST(ScoreProfile, WeakestTranslationOfPlainMatrices) {
  // Strong in x, weak in y.
  const Point2D w = weakest_translation({100, 0, 0, 0, 1, 0, 0, 0, 50});
  EXPECT_NEAR(std::abs(w.y), 1.0, 1e-12);
  // A corridor at 30 degrees: information across it only.
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const Point2D n{-s, c};  // across
  const Point2D v =
      weakest_translation({n.x * n.x, n.x * n.y, 0, n.x * n.y, n.y * n.y, 0, 0, 0, 1});
  EXPECT_NEAR(std::abs(v.x * c + v.y * s), 1.0, 1e-9);
  // Nothing known: any unit vector, here x.
  const Point2D z = weakest_translation({0, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(std::hypot(z.x, z.y), 1.0);
}

TEST(ScoreProfile, BadArgumentsAreRefused) {
  const auto world = corridor();
  const GlobalSearcher searcher(grid_of(world, 34.0, 10.0));
  const std::vector<Point2D> points = {{0.0, -1.0}};
  EXPECT_THROW(score_profile(searcher.fine(), points, {}, {0.0, 0.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(score_profile(searcher.fine(), points, {}, {1.0, 0.0}, -1.0), std::invalid_argument);
  EXPECT_THROW(score_profile(searcher.fine(), points, {}, {std::nan(""), 0.0}, 1.0),
               std::invalid_argument);
  EXPECT_DOUBLE_EQ(ambiguous_extent(ScoreProfile{}, 0.9), 0.0);
}

}  // namespace
}  // namespace sensornet::registration

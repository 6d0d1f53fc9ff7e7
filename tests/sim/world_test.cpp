#include "sensornet/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sensornet::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-9;

// 10 x 10 cells of 0.1 m, origin (0, 0): a wall column at ix = 7 and a wall row at iy = 8.
OccupancyGrid test_grid(Pose2D origin = {}) {
  OccupancyGrid g;
  g.resolution = 0.1;
  g.width = 10;
  g.height = 10;
  g.origin = origin;
  g.data.assign(100, OccupancyGrid::kFree);
  for (uint32_t iy = 0; iy < 10; ++iy) g.data[iy * 10 + 7] = OccupancyGrid::kOccupied;
  for (uint32_t ix = 0; ix < 7; ++ix) g.data[8 * 10 + ix] = OccupancyGrid::kOccupied;
  return g;
}

TEST(SimWorld, AxisAlignedRaysStopAtTheCellBoundary) {
  const World w(test_grid());
  // From inside cell (2, 5), not at its centre.
  EXPECT_NEAR(w.cast(0.25, 0.55, 0.0, 10.0), 0.45, kTol);      // to x = 0.7
  EXPECT_NEAR(w.cast(0.25, 0.55, kPi / 2, 10.0), 0.25, kTol);  // to y = 0.8
  EXPECT_NEAR(w.cast(0.213, 0.0, kPi / 2, 10.0), 0.8, kTol);   // from the grid's edge
  EXPECT_EQ(w.cast(0.25, 0.55, kPi, 10.0), kNoHit);            // leaves the grid
  EXPECT_EQ(w.cast(0.25, 0.55, -kPi / 2, 10.0), kNoHit);
  // From outside the grid, entering it.
  EXPECT_NEAR(w.cast(-1.0, 0.55, 0.0, 10.0), 1.7, kTol);
  EXPECT_NEAR(w.cast(0.95, 0.55, kPi, 10.0), 0.15, kTol);  // from the right, to x = 0.8
  EXPECT_EQ(w.cast(-1.0, 2.0, 0.0, 10.0), kNoHit);         // passes above the grid
}

TEST(SimWorld, DiagonalRays) {
  OccupancyGrid g = test_grid();
  g.data.assign(100, OccupancyGrid::kFree);
  g.data[5 * 10 + 5] = OccupancyGrid::kOccupied;  // one cell: [0.5, 0.6] x [0.5, 0.6]
  const World w(g);
  // y = x - 0.05 enters the cell through its bottom face at (0.55, 0.5).
  EXPECT_NEAR(w.cast(0.05, 0.0, kPi / 4, 10.0), std::hypot(0.5, 0.5), kTol);
  // 30 degrees from (0.15, 0.32): y = 0.32 + (x - 0.15) tan 30; enters through the left
  // face x = 0.5 at y = 0.522.
  const double t = 0.35 / std::cos(kPi / 6);
  ASSERT_GT(0.32 + t * 0.5, 0.5);
  EXPECT_NEAR(w.cast(0.15, 0.32, kPi / 6, 10.0), t, kTol);
  // From the top right going down-left (negative steps): enters through the right face.
  EXPECT_NEAR(
      w.cast(0.9, 0.9, -3 * kPi / 4 + 0.1, 10.0),
      [] {
        // Solve for the first crossing of y = 0.6 or x = 0.6.
        const double a = -3 * kPi / 4 + 0.1;
        const double ty = (0.6 - 0.9) / std::sin(a);
        const double tx = (0.6 - 0.9) / std::cos(a);
        return std::max(tx, ty);
      }(),
      kTol);
}

TEST(SimWorld, CornerTouchingWallsAreNotGaps) {
  OccupancyGrid g = test_grid();
  g.data.assign(100, OccupancyGrid::kFree);
  // A diagonal chain of cells touching at corners: (3,4) and (4,3).
  g.data[4 * 10 + 3] = OccupancyGrid::kOccupied;
  g.data[3 * 10 + 4] = OccupancyGrid::kOccupied;
  const World w(g);
  // 45 degrees through the shared corner (0.4, 0.4), from the centre of (1, 1).
  EXPECT_NEAR(w.cast(0.15, 0.15, kPi / 4, 10.0), std::hypot(0.25, 0.25), 1e-8);
}

TEST(SimWorld, StartInsideAWallAndMaxRange) {
  const World w(test_grid());
  EXPECT_EQ(w.cast(0.75, 0.55, 0.0, 10.0), 0.0);
  EXPECT_EQ(w.cast(0.25, 0.55, 0.0, 0.4), kNoHit);  // the wall is at 0.45
  EXPECT_NEAR(w.cast(0.25, 0.55, 0.0, 0.45 + 1e-12), 0.45, kTol);
}

TEST(SimWorld, QueriesAndBounds) {
  const World w(test_grid({-1.0, 2.0, 0.0}));
  EXPECT_TRUE(w.inside(-1.0, 2.0));
  EXPECT_TRUE(w.inside(-0.01, 2.99));
  EXPECT_FALSE(w.inside(0.0, 2.5));  // the right edge is outside (cells are [lo, hi))
  EXPECT_FALSE(w.inside(-1.01, 2.5));
  EXPECT_TRUE(w.occupied(-1.0 + 0.75, 2.05));
  EXPECT_FALSE(w.occupied(-1.0 + 0.65, 2.05));
  EXPECT_FALSE(w.occupied(5.0, 5.0));
  const Bounds b = w.bounds();
  EXPECT_NEAR(b.min_x, -1.0, kTol);
  EXPECT_NEAR(b.min_y, 2.0, kTol);
  EXPECT_NEAR(b.max_x, 0.0, kTol);
  EXPECT_NEAR(b.max_y, 3.0, kTol);
  EXPECT_NEAR(w.cast(-1.0 + 0.25, 2.55, 0.0, 10.0), 0.45, kTol);
}

TEST(SimWorld, RotatedOrigin) {
  // Grid x axis along world +y: grid point (gx, gy) is world (1 - gy, 2 + gx).
  const World w(test_grid({1.0, 2.0, kPi / 2}));
  EXPECT_NEAR(w.cast(1.0 - 0.55, 2.0 + 0.25, kPi / 2, 10.0), 0.45, kTol);
  EXPECT_TRUE(w.occupied(1.0 - 0.55, 2.0 + 0.75));
  const Bounds b = w.bounds();
  EXPECT_NEAR(b.min_x, 0.0, kTol);
  EXPECT_NEAR(b.max_x, 1.0, kTol);
  EXPECT_NEAR(b.min_y, 2.0, kTol);
  EXPECT_NEAR(b.max_y, 3.0, kTol);
}

TEST(SimWorld, ThresholdAndUnknownCells) {
  OccupancyGrid g = test_grid();
  g.data.assign(100, OccupancyGrid::kFree);
  g.data[5 * 10 + 3] = 64;
  g.data[5 * 10 + 5] = OccupancyGrid::kUnknown;
  g.data[5 * 10 + 8] = 65;
  const World w(g);
  EXPECT_NEAR(w.cast(0.05, 0.55, 0.0, 10.0), 0.75, kTol);  // 64 and unknown pass
  EXPECT_TRUE(w.unknown(0.55, 0.55));
  EXPECT_FALSE(w.occupied(0.55, 0.55));
  WorldOptions options;
  options.unknown_is_wall = true;
  options.occupied_threshold = 60;
  const World strict(g, options);
  EXPECT_NEAR(strict.cast(0.05, 0.55, 0.0, 10.0), 0.25, kTol);  // 64 >= 60 now
  EXPECT_TRUE(strict.occupied(0.55, 0.55));
}

TEST(SimWorld, RejectsBadGrids) {
  OccupancyGrid g = test_grid();
  g.data.pop_back();
  EXPECT_THROW(World{g}, std::invalid_argument);
  g = test_grid();
  g.resolution = 0.0;
  EXPECT_THROW(World{g}, std::invalid_argument);
  WorldOptions options;
  options.occupied_threshold = 0;
  EXPECT_THROW(World(test_grid(), options), std::invalid_argument);
}

TEST(SimWalker, PositionIsAPureFunctionOfTime) {
  Walker w;
  w.path = {{0, 0}, {2, 0}, {2, 1}};  // length 3
  w.speed = 1.0;
  w.start_time = 10.0;
  const auto at = [&](double t) { return w.position_at(t); };
  EXPECT_EQ(at(10.0), (Point2D{0, 0}));
  EXPECT_NEAR(at(11.5).x, 1.5, kTol);
  EXPECT_NEAR(at(12.5).y, 0.5, kTol);
  EXPECT_NEAR(at(13.0).y, 1.0, kTol);  // the end: turns back
  EXPECT_NEAR(at(13.5).y, 0.5, kTol);
  EXPECT_NEAR(at(15.5).x, 0.5, kTol);
  EXPECT_NEAR(at(16.0).x, 0.0, kTol);  // back at the start after 2 x 3 m
  EXPECT_NEAR(at(9.5).x, 0.5, kTol);   // before start_time: mirrored backwards
  EXPECT_EQ(at(12.25), at(12.25));
  w.mode = Walker::Mode::kLoop;  // closing segment (2,1) -> (0,0): length 3 + sqrt 5
  const double loop = 3.0 + std::sqrt(5.0);
  EXPECT_NEAR(at(10.0 + loop).x, 0.0, kTol);
  EXPECT_NEAR(at(10.0 + loop).y, 0.0, kTol);
  EXPECT_NEAR(at(13.0 + std::sqrt(5.0) / 2).x, 1.0, kTol);
  EXPECT_NEAR(at(13.0 + std::sqrt(5.0) / 2).y, 0.5, kTol);
}

TEST(SimWalker, Validation) {
  Walker w;
  EXPECT_THROW(w.validate(), std::invalid_argument);  // no path
  w.path = {{0, 0}};
  EXPECT_NO_THROW(w.validate());
  w.radius = 0.0;
  try {
    w.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos);
  }
  w.radius = 0.2;
  w.speed = -1.0;
  EXPECT_THROW(w.validate(), std::invalid_argument);
}

TEST(SimWorld, WalkerIsHitAndNearestWins) {
  OccupancyGrid g = test_grid();
  World w(g);
  Walker p;
  p.path = {{0.45, 0.55}};
  p.radius = 0.1;
  w.add_walker(p);
  EXPECT_NEAR(w.cast(0.05, 0.55, 0.0, 10.0, 0.0), 0.3, kTol);   // the walker's near side
  EXPECT_NEAR(w.cast(0.05, 0.55, 0.0, 10.0), 0.65, kTol);       // walls only
  EXPECT_NEAR(w.cast(0.05, 0.70, 0.0, 10.0, 0.0), 0.65, kTol);  // misses the walker
  EXPECT_EQ(w.cast(0.45, 0.55, kPi, 10.0, 0.0), 0.0);           // origin inside it
}

}  // namespace
}  // namespace sensornet::sim

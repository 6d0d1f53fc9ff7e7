#include "sensornet/mapping/ray_traversal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

namespace sensornet::mapping {
namespace {

using Cells = std::vector<CellIndex>;

TEST(MappingTraversal, AxisAlignedPositiveX) {
  EXPECT_EQ(segment_cells({0.5, 0.5}, {3.5, 0.5}), (Cells{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
}

TEST(MappingTraversal, AxisAlignedNegativeY) {
  EXPECT_EQ(segment_cells({1.2, 2.7}, {1.2, -0.3}), (Cells{{1, 2}, {1, 1}, {1, 0}, {1, -1}}));
}

TEST(MappingTraversal, DiagonalThroughCornersStepsDiagonally) {
  // Passes exactly through lattice points (1,1), (2,2), (3,3): the side cells are only
  // touched at a point and are not crossed.
  EXPECT_EQ(segment_cells({0.5, 0.5}, {3.5, 3.5}), (Cells{{0, 0}, {1, 1}, {2, 2}, {3, 3}}));
  EXPECT_EQ(segment_cells({3.5, 0.5}, {0.5, 3.5}), (Cells{{3, 0}, {2, 1}, {1, 2}, {0, 3}}));
}

TEST(MappingTraversal, ShallowDiagonalExactList) {
  // (0.5, 0.5) -> (4.5, 2.5): slope 1/2. Crossings: x=1 at y=0.75, y=1 at x=1.5, x=2 at
  // y=1.25, x=3 at y=1.75, y=2 at x=3.5, x=4 at y=2.25 (t = .125 .25 .375 .625 .75 .875).
  EXPECT_EQ(segment_cells({0.5, 0.5}, {4.5, 2.5}),
            (Cells{{0, 0}, {1, 0}, {1, 1}, {2, 1}, {3, 1}, {3, 2}, {4, 2}}));
}

TEST(MappingTraversal, SlopeTwoThroughLatticePoint) {
  // (0, 0) -> (2, 4) passes the lattice point (1, 2) exactly: from cell (0,1) straight to (1,2).
  EXPECT_EQ(segment_cells({0.0, 0.0}, {2.0, 4.0}), (Cells{{0, 0}, {0, 1}, {1, 2}, {1, 3}}));
}

TEST(MappingTraversal, StartOnBoundaryMovingAway) {
  // x = 2.0 moving -x: cell 2 is only touched at its edge, the first cell is 1.
  EXPECT_EQ(segment_cells({2.0, 0.5}, {0.5, 0.5}), (Cells{{1, 0}, {0, 0}}));
  // Moving +x from the same boundary starts in cell 2.
  EXPECT_EQ(segment_cells({2.0, 0.5}, {3.5, 0.5}), (Cells{{2, 0}, {3, 0}}));
  // Starting on a corner, moving down-left.
  EXPECT_EQ(segment_cells({2.0, 2.0}, {0.5, 0.5}), (Cells{{1, 1}, {0, 0}}));
}

TEST(MappingTraversal, EndOnBoundaryStopsInArrivalCell) {
  EXPECT_EQ(segment_cells({0.5, 0.5}, {2.0, 0.5}), (Cells{{0, 0}, {1, 0}}));
  EXPECT_EQ(segment_cells({2.5, 0.5}, {1.0, 0.5}), (Cells{{2, 0}, {1, 0}}));
}

TEST(MappingTraversal, AlongGridLineUsesCellsAbove) {
  EXPECT_EQ(segment_cells({0.5, 1.0}, {2.5, 1.0}), (Cells{{0, 1}, {1, 1}, {2, 1}}));
}

TEST(MappingTraversal, ZeroLengthVisitsOneCell) {
  EXPECT_EQ(segment_cells({1.3, -2.7}, {1.3, -2.7}), (Cells{{1, -3}}));
  EXPECT_EQ(segment_cells({2.0, 2.0}, {2.0, 2.0}), (Cells{{2, 2}}));
}

TEST(MappingTraversal, WithinOneCell) {
  EXPECT_EQ(segment_cells({1.1, 1.1}, {1.9, 1.7}), (Cells{{1, 1}}));
}

TEST(MappingTraversal, NonFiniteAndHugeInputsVisitNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(segment_cells({0.0, 0.0}, {nan, 1.0}).empty());
  EXPECT_TRUE(segment_cells({nan, 0.0}, {1.0, 1.0}).empty());
  EXPECT_TRUE(segment_cells({0.0, 0.0}, {inf, 0.0}).empty());
  EXPECT_TRUE(segment_cells({0.0, 0.0}, {0.0, -1e12}).empty());
}

TEST(MappingTraversal, WorldRayUsesGeometry) {
  const GridGeometry g(0.5, {-1.0, -1.0, 0.0}, 4, 4);
  // world (-0.75, -0.75) -> (0.25, -0.75): grid (0.5, 0.5) -> (2.5, 0.5)
  EXPECT_EQ(ray_cells(g, {-0.75, -0.75}, {0.25, -0.75}), (Cells{{0, 0}, {1, 0}, {2, 0}}));
}

TEST(MappingTraversal, RandomSegmentsAreConnectedAndEndRight) {
  // Properties on 2000 random segments: consecutive cells are 4- or 8-neighbours (8 only
  // at an exact corner, which random doubles essentially never hit), no cell repeats, the
  // first/last cells contain the end points, and the count is 1 + |dx| + |dy| crossings.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int k = 0; k < 2000; ++k) {
    const Point2D a{u(rng), u(rng)};
    const Point2D b{u(rng), u(rng)};
    const Cells cells = segment_cells(a, b);
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(),
              (CellIndex{static_cast<int>(std::floor(a.x)), static_cast<int>(std::floor(a.y))}));
    EXPECT_EQ(cells.back(),
              (CellIndex{static_cast<int>(std::floor(b.x)), static_cast<int>(std::floor(b.y))}));
    const auto expected = static_cast<std::size_t>(
        1 + std::abs(static_cast<int>(std::floor(b.x)) - static_cast<int>(std::floor(a.x))) +
        std::abs(static_cast<int>(std::floor(b.y)) - static_cast<int>(std::floor(a.y))));
    EXPECT_EQ(cells.size(), expected);
    for (std::size_t i = 1; i < cells.size(); ++i) {
      EXPECT_EQ(std::abs(cells[i].x - cells[i - 1].x) + std::abs(cells[i].y - cells[i - 1].y), 1)
          << "segment " << k << " step " << i;
    }
    // Every visited cell really intersects the segment: the segment's distance to the cell
    // centre along the normal is at most the cell's half-diagonal projection.
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double len = std::hypot(dx, dy);
    for (const CellIndex& c : cells) {
      const double cx = c.x + 0.5 - a.x;
      const double cy = c.y + 0.5 - a.y;
      const double normal_dist = std::abs(cx * dy - cy * dx) / len;
      const double reach = 0.5 * (std::abs(dx) + std::abs(dy)) / len;
      EXPECT_LE(normal_dist, reach + 1e-9);
    }
  }
}

}  // namespace
}  // namespace sensornet::mapping

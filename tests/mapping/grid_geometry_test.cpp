#include "sensornet/mapping/grid_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace sensornet::mapping {
namespace {

TEST(MappingGeometry, WorldToCellUsesFloorAndOrigin) {
  const GridGeometry g(0.5, {-1.0, 2.0, 0.0}, 8, 4);
  EXPECT_EQ(g.world_to_cell({-1.0, 2.0}), (CellIndex{0, 0}));
  EXPECT_EQ(g.world_to_cell({-0.75, 2.25}), (CellIndex{0, 0}));
  EXPECT_EQ(g.world_to_cell({-0.5, 2.5}), (CellIndex{1, 1}));  // boundary: cell above/right
  EXPECT_EQ(g.world_to_cell({-1.25, 1.9}), (CellIndex{-1, -1}));
  EXPECT_EQ(g.world_to_cell({2.99, 3.99}), (CellIndex{7, 3}));
  EXPECT_TRUE(g.contains({7, 3}));
  EXPECT_FALSE(g.contains({8, 3}));
  EXPECT_FALSE(g.contains({0, 4}));
  EXPECT_FALSE(g.contains({-1, 0}));
  EXPECT_FALSE(g.contains_world({3.0, 2.5}));  // x = 3.0 is cell 8: outside
  EXPECT_TRUE(g.contains_world({2.999, 2.5}));
}

TEST(MappingGeometry, CentreCornerAndRowMajorIndex) {
  const GridGeometry g(0.25, {1.0, 1.0, 0.0}, 5, 3);
  EXPECT_EQ(g.cell_center({2, 1}), (Point2D{1.625, 1.375}));
  EXPECT_EQ(g.cell_corner({2, 1}), (Point2D{1.5, 1.25}));
  EXPECT_EQ(g.size(), 15U);
  EXPECT_EQ(g.index({0, 0}), 0U);
  EXPECT_EQ(g.index({4, 0}), 4U);
  EXPECT_EQ(g.index({0, 1}), 5U);
  EXPECT_EQ(g.index({3, 2}), 13U);
  EXPECT_EQ(g.cell(13), (CellIndex{3, 2}));
  for (std::size_t i = 0; i < g.size(); ++i) EXPECT_EQ(g.index(g.cell(i)), i);
}

TEST(MappingGeometry, RotatedOriginRoundTrips) {
  // Grid x axis along world +y: cell (1, 0) lies at world (ox, oy + 1.5 * res).
  const GridGeometry g(0.1, {2.0, 3.0, std::numbers::pi / 2}, 10, 10);
  const Point2D c = g.cell_center({1, 0});
  EXPECT_NEAR(c.x, 2.0 - 0.05, 1e-12);
  EXPECT_NEAR(c.y, 3.0 + 0.15, 1e-12);
  EXPECT_EQ(g.world_to_cell(c), (CellIndex{1, 0}));
  const Point2D back = g.grid_to_world(g.world_to_grid({2.37, 3.81}));
  EXPECT_NEAR(back.x, 2.37, 1e-12);
  EXPECT_NEAR(back.y, 3.81, 1e-12);
}

TEST(MappingGeometry, NonFiniteAndFarPointsAreOutside) {
  const GridGeometry g(0.05, {}, 100, 100);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(g.contains_world({nan, 0.0}));
  EXPECT_FALSE(g.contains_world({0.0, inf}));
  EXPECT_FALSE(g.contains_world({1e300, 0.0}));
  EXPECT_EQ(g.world_to_cell({nan, nan}), GridGeometry::kInvalidCell);
}

TEST(MappingGeometry, RejectsBadParameters) {
  EXPECT_THROW(GridGeometry(0.0, {}, 1, 1), std::invalid_argument);
  EXPECT_THROW(GridGeometry(-0.05, {}, 1, 1), std::invalid_argument);
  EXPECT_THROW(GridGeometry(std::nan(""), {}, 1, 1), std::invalid_argument);
  EXPECT_THROW(GridGeometry(0.05, {}, 0, 1), std::invalid_argument);
  EXPECT_THROW(GridGeometry(0.05, {}, 1, -3), std::invalid_argument);
  EXPECT_THROW(GridGeometry(0.05, {std::nan(""), 0.0, 0.0}, 1, 1), std::invalid_argument);
  EXPECT_THROW(GridGeometry(0.05, {}, 1 << 20, 1 << 20), std::invalid_argument);
  try {
    GridGeometry(0.05, {}, 10, 0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("height"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sensornet::mapping

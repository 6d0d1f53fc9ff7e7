// Synthetic known-pose mapping: a rectangular room, scans simulated analytically from a
// few poses, inserted with the inverse sensor model; the map must agree with the room.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "sensornet/mapping/inverse_sensor_model.hpp"

namespace sensornet::mapping {
namespace {

// Room interior [0, 6] x [0, 4] m; walls are its four sides.
constexpr double kRoomW = 6.0;
constexpr double kRoomH = 4.0;
constexpr double kRes = 0.05;

// URG-04LX: 683 beams over 240 deg, 2 pi / 1024 apart, with Gaussian range noise of
// sigma = max(10 mm, 1 % of range) (datasheet: +-30 mm below 1 m, +-3 % beyond, as bounds).
LaserScan simulate_scan(const Pose2D& pose, std::mt19937& rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  LaserScan scan;
  scan.angle_increment = static_cast<float>(2.0 * std::numbers::pi / 1024.0);
  scan.angle_min = -341.0F * scan.angle_increment;
  scan.range_min = 0.02F;
  scan.range_max = 5.6F;
  for (int i = 0; i < 683; ++i) {
    const double a = pose.theta + double{scan.angle_min} + i * double{scan.angle_increment};
    const double dx = std::cos(a);
    const double dy = std::sin(a);
    // Distance from inside the rectangle to its boundary along (dx, dy).
    double t = std::numeric_limits<double>::infinity();
    if (dx > 0) t = std::min(t, (kRoomW - pose.x) / dx);
    if (dx < 0) t = std::min(t, (0.0 - pose.x) / dx);
    if (dy > 0) t = std::min(t, (kRoomH - pose.y) / dy);
    if (dy < 0) t = std::min(t, (0.0 - pose.y) / dy);
    const double noisy = t + std::max(0.01, 0.01 * t) * unit(rng);
    scan.ranges.push_back(noisy > 5.6 ? std::numeric_limits<float>::infinity()
                                      : static_cast<float>(noisy));
  }
  return scan;
}

// Distance (m) from a point to the room's boundary (the union of the four wall segments).
double distance_to_walls(double x, double y) {
  const double cx = std::clamp(x, 0.0, kRoomW);
  const double cy = std::clamp(y, 0.0, kRoomH);
  const bool inside = x > 0 && x < kRoomW && y > 0 && y < kRoomH;
  if (!inside) return std::hypot(x - cx, y - cy);
  return std::min({x, kRoomW - x, y, kRoomH - y});
}

TEST(MappingKnownPose, RectangularRoomAgreesWithGroundTruth) {
  // Grid with margin; origin offset by half a cell so the walls run through cell centres
  // (a wall is then exactly one cell thick in the ground truth).
  const GridGeometry geo(kRes, {-0.5 - kRes / 2, -0.5 - kRes / 2, 0.0}, 141, 101);
  LogOddsGrid grid(geo);
  const std::vector<Pose2D> poses = {{1.5, 1.0, 0.0},
                                     {4.5, 3.0, std::numbers::pi},
                                     {3.0, 2.0, std::numbers::pi / 2},
                                     {1.0, 3.0, -std::numbers::pi / 4},
                                     {5.2, 0.8, 2.5}};
  std::size_t hits = 0;
  std::mt19937 rng(2024);
  for (const Pose2D& pose : poses) {
    for (int repeat = 0; repeat < 5; ++repeat) {  // a fixed sensor scans again, new noise
      hits += insert_scan(grid, simulate_scan(pose, rng), pose).beams_used;
    }
  }
  ASSERT_GT(hits, 0U);

  // Metric: a cell counts if it was observed (touched by at least one update). Its map
  // class is occupied iff p > 0.5, else free. Ground truth: a cell whose centre is within
  // half a cell of a wall is occupied; within 1.5 cells ("one cell of a wall boundary") it
  // may be either and counts as agreeing; further in it is free, further out (behind a
  // wall) solid, i.e. occupied. agreement = agreeing observed cells / observed cells.
  std::size_t observed = 0;
  std::size_t agree = 0;
  std::size_t decisive = 0;  // observed cells not in the "either" band
  std::size_t decisive_agree = 0;
  std::size_t interior = 0;
  std::size_t interior_observed = 0;
  std::size_t wall = 0;
  std::size_t wall_occupied = 0;
  for (std::size_t i = 0; i < geo.size(); ++i) {
    const Point2D c = geo.cell_center(geo.cell(i));
    const double d = distance_to_walls(c.x, c.y) / kRes;  // in cells
    const bool inside = c.x > 0 && c.x < kRoomW && c.y > 0 && c.y < kRoomH;
    const bool truth_wall = d < 0.5;
    const bool either = !truth_wall && d <= 1.5;
    const bool truth_occupied = truth_wall || !inside;
    if (inside && !truth_wall && !either) {
      ++interior;
      interior_observed += grid.observed(i) ? 1U : 0U;
    }
    if (truth_wall) {
      ++wall;
      wall_occupied += grid.observed(i) && grid.raw(i) > 0 ? 1U : 0U;
    }
    if (!grid.observed(i)) continue;
    ++observed;
    const bool map_occupied = grid.raw(i) > 0;
    if (either || map_occupied == truth_occupied) ++agree;
    if (!either) {
      ++decisive;
      decisive_agree += map_occupied == truth_occupied ? 1U : 0U;
    }
  }
  const double agreement = static_cast<double>(agree) / static_cast<double>(observed);
  const double decisive_agreement =
      static_cast<double>(decisive_agree) / static_cast<double>(decisive);
  const double coverage = static_cast<double>(interior_observed) / static_cast<double>(interior);
  const double walls_found = static_cast<double>(wall_occupied) / static_cast<double>(wall);
  RecordProperty("agreement", std::to_string(agreement));
  std::printf(
      "observed %zu cells, agreement %.4f, decisive-only %.4f, interior coverage %.4f, "
      "wall cells occupied %.4f\n",
      observed, agreement, decisive_agreement, coverage, walls_found);
  EXPECT_GE(agreement, 0.95);
  EXPECT_GE(decisive_agreement, 0.95);  // the "either" band is not what carries the score
  EXPECT_GE(coverage, 0.90);            // the map is not trivially small
  EXPECT_GE(walls_found, 0.80);         // and the walls are in it
}

}  // namespace
}  // namespace sensornet::mapping

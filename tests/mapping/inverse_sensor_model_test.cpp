#include "sensornet/mapping/inverse_sensor_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace sensornet::mapping {
namespace {

// 0.5 m cells (binary-exact), 20 x 20 cells from the world origin. Sensor poses at cell
// centres (x.25 / x.75 m) keep the hand computations exact.
LogOddsGrid make_grid() { return LogOddsGrid(GridGeometry(0.5, {0.0, 0.0, 0.0}, 20, 20)); }

LaserScan single_beam(float angle, float range) {
  LaserScan scan;
  scan.angle_min = angle;
  scan.angle_increment = 0.0F;
  scan.range_min = 0.02F;
  scan.range_max = 5.6F;
  scan.ranges = {range};
  return scan;
}

constexpr int kMiss = -415;
constexpr int kHit = 868;

// Every cell's raw value, as {cell -> value} for the observed ones.
std::vector<std::pair<CellIndex, int>> observed_cells(const LogOddsGrid& grid) {
  std::vector<std::pair<CellIndex, int>> out;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid.observed(i)) out.emplace_back(grid.geometry().cell(i), grid.raw(i));
  }
  return out;
}

using Observed = std::vector<std::pair<CellIndex, int>>;

TEST(MappingInsertScan, BeamAlongAxis) {
  LogOddsGrid grid = make_grid();
  // Sensor at grid (4.5, 4.5), 1.5 m = 3 cells along +x: end (7.5, 4.5).
  const ScanInsertStats stats = insert_scan(grid, single_beam(0.0F, 1.5F), {2.25, 2.25, 0.0});
  EXPECT_EQ(stats, (ScanInsertStats{1, 0, 0, 4}));
  EXPECT_EQ(observed_cells(grid),
            (Observed{{{4, 4}, kMiss}, {{5, 4}, kMiss}, {{6, 4}, kMiss}, {{7, 4}, kHit}}));
}

TEST(MappingInsertScan, BeamAlongAxisUsesSensorHeading) {
  LogOddsGrid grid = make_grid();
  // Sensor facing +y, beam at -90 deg in the sensor frame: points along +x in the map.
  insert_scan(grid, single_beam(static_cast<float>(-std::numbers::pi / 2), 1.0F),
              {2.25, 2.25, std::numbers::pi / 2});
  EXPECT_EQ(observed_cells(grid), (Observed{{{4, 4}, kMiss}, {{5, 4}, kMiss}, {{6, 4}, kHit}}));
}

TEST(MappingInsertScan, DiagonalBeamExactCells) {
  LogOddsGrid grid = make_grid();
  // From grid (4.5, 4.5) to (8.5, 6.5): slope 1/2, no lattice corners on the way.
  // Crossings x=5 (y 4.75), y=5 (x 5.5), x=6, x=7, y=6 (x 7.5), x=8.
  const float angle = static_cast<float>(std::atan2(1.0, 2.0));
  const float range = static_cast<float>(std::sqrt(20.0) * 0.5);
  const ScanInsertStats stats = insert_scan(grid, single_beam(angle, range), {2.25, 2.25, 0.0});
  EXPECT_EQ(stats.cells_updated, 7U);
  EXPECT_EQ(observed_cells(grid), (Observed{{{4, 4}, kMiss},
                                            {{5, 4}, kMiss},
                                            {{5, 5}, kMiss},
                                            {{6, 5}, kMiss},
                                            {{7, 5}, kMiss},
                                            {{7, 6}, kMiss},
                                            {{8, 6}, kHit}}));
}

TEST(MappingInsertScan, BeamFromCellBoundary) {
  LogOddsGrid grid = make_grid();
  // Sensor on the boundary x = 2.0 m (grid 4.0) looking -x: cell (4, 4) is not crossed.
  // 1 m = 2 cells: ends exactly on grid x = 2.0, arriving from the right -> hit in cell 2.
  insert_scan(grid, single_beam(static_cast<float>(std::numbers::pi), 1.0F), {2.0, 2.25, 0.0});
  EXPECT_EQ(observed_cells(grid), (Observed{{{2, 4}, kHit}, {{3, 4}, kMiss}}));
}

TEST(MappingInsertScan, NoReturnClearsUpToCapAndMarksNothing) {
  LogOddsGrid grid = make_grid();
  ScanInsertOptions opt;
  opt.no_return_clear_range = 1.5;  // 3 cells: grid (4.5, 4.5) -> (7.5, 4.5), last included
  const ScanInsertStats stats = insert_scan(
      grid, single_beam(0.0F, std::numeric_limits<float>::infinity()), {2.25, 2.25, 0.0}, opt);
  EXPECT_EQ(stats, (ScanInsertStats{0, 1, 0, 4}));
  EXPECT_EQ(observed_cells(grid),
            (Observed{{{4, 4}, kMiss}, {{5, 4}, kMiss}, {{6, 4}, kMiss}, {{7, 4}, kMiss}}));
}

TEST(MappingInsertScan, ReturnsBeyondCutoffOrRangeMaxAreNoReturns) {
  ScanInsertOptions opt;
  opt.range_cutoff = 2.0;                           // 4 cells
  opt.no_return_clear_range = 3.0;                  // capped by the cutoff: min(2.0, 3.0) = 2.0
  for (const float r : {2.0F, 2.7F, 5.6F, 7.0F}) {  // >= cutoff, and >= range_max
    LogOddsGrid grid = make_grid();
    const ScanInsertStats stats = insert_scan(grid, single_beam(0.0F, r), {2.25, 2.25, 0.0}, opt);
    EXPECT_EQ(stats, (ScanInsertStats{0, 1, 0, 5})) << r;
    // grid (4.5, 4.5) -> (8.5, 4.5): cells 4..8, all free
    EXPECT_EQ(
        observed_cells(grid),
        (Observed{
            {{4, 4}, kMiss}, {{5, 4}, kMiss}, {{6, 4}, kMiss}, {{7, 4}, kMiss}, {{8, 4}, kMiss}}))
        << r;
  }
  // range_max applies below the cutoff too
  LogOddsGrid grid = make_grid();
  LaserScan scan = single_beam(0.0F, 1.2F);
  scan.range_max = 1.0F;
  EXPECT_EQ(insert_scan(grid, scan, {2.25, 2.25, 0.0}, opt).no_return_beams, 1U);
}

TEST(MappingInsertScan, InvalidRangesNeverMarkOccupied) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  LaserScan scan;
  scan.angle_min = 0.0F;
  scan.angle_increment = static_cast<float>(std::numbers::pi / 2);  // +x, +y, -x, -y, +x
  scan.range_min = 0.02F;
  scan.range_max = 5.6F;
  scan.ranges = {nan, -1.0F, 0.0F, -inf, 0.01F};
  ScanInsertOptions opt;
  opt.no_return_clear_range = 1.0;  // 2 cells
  {
    LogOddsGrid grid = make_grid();
    const ScanInsertStats stats = insert_scan(grid, scan, {2.25, 2.25, 0.0}, opt);
    EXPECT_EQ(stats.invalid_beams, 5U);
    EXPECT_EQ(stats.beams_used, 0U);
    EXPECT_EQ(stats.no_return_beams, 0U);
    // A plus shape of free cells around (4, 4), 2 cells each way; each cell once per scan.
    const std::set<std::pair<int, int>> expected = {{4, 4}, {5, 4}, {6, 4}, {4, 5}, {4, 6},
                                                    {3, 4}, {2, 4}, {4, 3}, {4, 2}};
    std::set<std::pair<int, int>> got;
    for (const auto& [c, v] : observed_cells(grid)) {
      got.insert({c.x, c.y});
      EXPECT_EQ(v, kMiss);
    }
    EXPECT_EQ(got, expected);
    EXPECT_EQ(stats.cells_updated, expected.size());
  }
  {
    LogOddsGrid grid = make_grid();
    opt.clear_invalid_beams = false;
    const ScanInsertStats stats = insert_scan(grid, scan, {2.25, 2.25, 0.0}, opt);
    EXPECT_EQ(stats, (ScanInsertStats{0, 0, 5, 0}));
    EXPECT_EQ(grid.observed_count(), 0U);
  }
  (void)inf;
}

TEST(MappingInsertScan, BeamsLeavingTheGridAreClipped) {
  LogOddsGrid grid = make_grid();
  // Grid x 18.5 -> 24.5: only cells 18, 19 are inside; the hit (24) is outside.
  ScanInsertStats stats = insert_scan(grid, single_beam(0.0F, 3.0F), {9.25, 2.25, 0.0});
  EXPECT_EQ(stats, (ScanInsertStats{1, 0, 0, 2}));
  EXPECT_EQ(observed_cells(grid), (Observed{{{18, 4}, kMiss}, {{19, 4}, kMiss}}));

  // Sensor outside the grid looking in: grid -2.5 -> 2.5, cells 0, 1 free, 2 hit.
  LogOddsGrid grid2 = make_grid();
  stats = insert_scan(grid2, single_beam(0.0F, 2.5F), {-1.25, 2.25, 0.0});
  EXPECT_EQ(stats, (ScanInsertStats{1, 0, 0, 3}));
  EXPECT_EQ(observed_cells(grid2), (Observed{{{0, 4}, kMiss}, {{1, 4}, kMiss}, {{2, 4}, kHit}}));
}

TEST(MappingInsertScan, EachCellOncePerScanAndHitsWin) {
  LaserScan scan = single_beam(0.0F, 1.5F);
  scan.ranges = {1.5F, 1.5F, 2.5F};  // two identical beams, one passing through the hit cell
  {
    LogOddsGrid grid = make_grid();
    const ScanInsertStats stats = insert_scan(grid, scan, {2.25, 2.25, 0.0});
    EXPECT_EQ(stats.cells_updated, 6U);
    // (7, 4) is a hit of beams 0/1 and on the free path of beam 2: the hit wins.
    EXPECT_EQ(observed_cells(grid), (Observed{{{4, 4}, kMiss},
                                              {{5, 4}, kMiss},
                                              {{6, 4}, kMiss},
                                              {{7, 4}, kHit},
                                              {{8, 4}, kMiss},
                                              {{9, 4}, kHit}}));
  }
  {
    ScanInsertOptions opt;
    opt.once_per_scan = false;  // per beam: each cell once, the hit never counted free
    LogOddsGrid grid = make_grid();
    const ScanInsertStats stats = insert_scan(grid, scan, {2.25, 2.25, 0.0}, opt);
    EXPECT_EQ(stats.cells_updated, 4U + 4U + 6U);
    EXPECT_EQ(observed_cells(grid), (Observed{{{4, 4}, 3 * kMiss},
                                              {{5, 4}, 3 * kMiss},
                                              {{6, 4}, 3 * kMiss},
                                              {{7, 4}, 2 * kHit + kMiss},
                                              {{8, 4}, kMiss},
                                              {{9, 4}, kHit}}));
  }
}

TEST(MappingInsertScan, GarbageRangesStayInBounds) {
  // Random garbage including huge, tiny, negative, NaN and inf ranges, sensor near a corner:
  // must not crash; every beam is classified exactly once.
  std::mt19937 rng(7);
  std::uniform_int_distribution<uint32_t> bits;
  LaserScan scan;
  scan.angle_min = -2.0F;
  scan.angle_increment = 0.01F;
  scan.range_min = 0.02F;
  scan.range_max = 5.6F;
  for (int i = 0; i < 2000; ++i) {
    const uint32_t b = bits(rng);
    float f = 0.0F;
    static_assert(sizeof f == sizeof b);
    std::memcpy(&f, &b, sizeof f);
    scan.ranges.push_back(f);
  }
  LogOddsGrid grid = make_grid();
  const ScanInsertStats stats = insert_scan(grid, scan, {0.1, 9.9, 0.3});
  EXPECT_EQ(stats.beams_used + stats.no_return_beams + stats.invalid_beams, 2000U);
  EXPECT_GT(stats.invalid_beams, 0U);
  EXPECT_LE(stats.cells_updated, grid.size());
}

TEST(MappingInsertScan, RejectsBadInput) {
  LogOddsGrid grid = make_grid();
  EXPECT_THROW(insert_scan(grid, single_beam(0.0F, 1.0F), {std::nan(""), 0.0, 0.0}),
               std::invalid_argument);
  LaserScan scan = single_beam(0.0F, 1.0F);
  scan.angle_increment = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(insert_scan(grid, scan, {}), std::invalid_argument);
  ScanInsertOptions opt;
  opt.range_cutoff = -1.0;
  try {
    insert_scan(grid, single_beam(0.0F, 1.0F), {}, opt);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("range_cutoff = -1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(grid.observed_count(), 0U);
}

}  // namespace
}  // namespace sensornet::mapping

#include "sensornet/mapping/log_odds_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace sensornet::mapping {
namespace {

GridGeometry small_geometry() { return GridGeometry(0.05, {0.0, 0.0, 0.0}, 4, 3); }

// Hand-computed with the defaults: round(1024 * ln(p / (1 - p))).
//   p_hit 0.7 -> 867.63 -> 868        p_miss 0.4 -> -415.20 -> -415
//   clamp 0.12 -> -2040.25 -> -2040   clamp 0.97 -> 3559.53 -> 3560
TEST(MappingLogOdds, DefaultFixedPointConstants) {
  const LogOddsGrid grid(small_geometry());
  EXPECT_EQ(grid.hit_delta(), 868);
  EXPECT_EQ(grid.miss_delta(), -415);
  EXPECT_EQ(grid.min_value(), -2040);
  EXPECT_EQ(grid.max_value(), 3560);
}

TEST(MappingLogOdds, HitsSaturateAtUpperClamp) {
  LogOddsGrid grid(small_geometry());
  const CellIndex c{1, 2};
  for (int k = 1; k <= 4; ++k) grid.update_hit(c);
  EXPECT_EQ(grid.raw(grid.geometry().index(c)), 4 * 868);  // 3472, not yet clamped
  grid.update_hit(c);
  EXPECT_EQ(grid.raw(grid.geometry().index(c)), 3560);  // 4340 clamped
  for (int k = 0; k < 100; ++k) grid.update_hit(c);
  EXPECT_EQ(grid.raw(grid.geometry().index(c)), 3560);
  EXPECT_NEAR(grid.probability(c), 0.97, 1e-4);
  // Clamping is what lets it come back: 3560 - 9 * 415 = -175 < 0 -> p < 0.5 after 9 misses.
  for (int k = 0; k < 8; ++k) grid.update_miss(c);
  EXPECT_GT(grid.probability(c), 0.5);
  grid.update_miss(c);
  EXPECT_LT(grid.probability(c), 0.5);
}

TEST(MappingLogOdds, MissesSaturateAtLowerClamp) {
  LogOddsGrid grid(small_geometry());
  const CellIndex c{0, 0};
  for (int k = 0; k < 4; ++k) grid.update_miss(c);
  EXPECT_EQ(grid.raw(0), -1660);
  grid.update_miss(c);
  EXPECT_EQ(grid.raw(0), -2040);  // -2075 clamped
  EXPECT_NEAR(grid.probability(c), 0.12, 1e-4);
  // From saturated free, 3 hits make it occupied: -2040 + 3 * 868 = 564 -> p = 0.634 < 0.65,
  // so it is uncertain after 3 and occupied after 4 (1432 -> p = 0.802).
  for (int k = 0; k < 3; ++k) grid.update_hit(c);
  EXPECT_EQ(grid.state(c), CellState::kUncertain);
  grid.update_hit(c);
  EXPECT_EQ(grid.state(c), CellState::kOccupied);
}

TEST(MappingLogOdds, StatesFollowThresholds) {
  LogOddsGrid grid(small_geometry());
  const CellIndex c{2, 1};
  EXPECT_EQ(grid.state(c), CellState::kUnknown);
  EXPECT_FALSE(grid.observed(c));
  grid.update_miss(c);  // p = 0.400
  EXPECT_TRUE(grid.observed(c));
  EXPECT_EQ(grid.state(c), CellState::kUncertain);
  grid.update_miss(c);
  grid.update_miss(c);  // -1245: p = 0.229 > 0.196
  EXPECT_EQ(grid.state(c), CellState::kUncertain);
  grid.update_miss(c);  // -1660: p = 0.165
  EXPECT_EQ(grid.state(c), CellState::kFree);
  const CellIndex d{3, 2};
  grid.update_hit(d);  // p = 0.700 >= 0.65
  EXPECT_EQ(grid.state(d), CellState::kOccupied);
  EXPECT_EQ(grid.observed_count(), 2U);
}

TEST(MappingLogOdds, ToOccupancyGridHandComputed) {
  LogOddsGrid grid(GridGeometry(0.05, {1.5, -2.0, 0.0}, 3, 2));
  grid.update_hit({0, 0});                                // 868 -> 70.008 -> 70
  grid.update_miss({1, 0});                               // -415 -> 40.005 -> 40
  for (int k = 0; k < 10; ++k) grid.update_hit({2, 0});   // 3560 -> 97.001 -> 97
  for (int k = 0; k < 10; ++k) grid.update_miss({0, 1});  // -2040 -> 12.003 -> 12
  grid.update_hit({1, 1});
  grid.update_miss({1, 1});  // 453 -> 60.88 -> 61
  // (2, 1) never observed -> -1
  const OccupancyGrid og = grid.to_occupancy_grid();
  EXPECT_EQ(og.width, 3U);
  EXPECT_EQ(og.height, 2U);
  EXPECT_EQ(og.resolution, 0.05);
  EXPECT_EQ(og.origin, (Pose2D{1.5, -2.0, 0.0}));
  EXPECT_EQ(og.data, (std::vector<int8_t>{70, 40, 97, 12, 61, -1}));

  const OccupancyGrid tri = grid.to_occupancy_grid(OccupancyExport::kTrinary);
  // occupied >= 0.65, free <= 0.196, else (or unobserved) -1
  EXPECT_EQ(tri.data, (std::vector<int8_t>{100, -1, 100, 0, -1, -1}));
}

TEST(MappingLogOdds, FromOccupancyGridHandComputed) {
  OccupancyGrid og;
  og.resolution = 0.1;
  og.width = 3;
  og.height = 2;
  og.origin = {-1.0, 2.0, 0.25};
  og.data = {-1, 0, 50, 70, 100, 12};
  const LogOddsGrid grid = LogOddsGrid::from_occupancy_grid(og);
  EXPECT_EQ(grid.geometry(), GridGeometry(0.1, {-1.0, 2.0, 0.25}, 3, 2));
  EXPECT_FALSE(grid.observed(CellIndex{0, 0}));
  EXPECT_TRUE(grid.observed(CellIndex{1, 0}));
  EXPECT_EQ(grid.raw(1), -2040);  // 0 clamps to 0.12
  EXPECT_EQ(grid.raw(2), 0);      // 0.5
  EXPECT_EQ(grid.raw(3), 868);    // 0.7 = p_hit
  EXPECT_EQ(grid.raw(4), 3560);   // 1.0 clamps to 0.97
  EXPECT_EQ(grid.raw(5), -2040);  // 0.12 exactly
  EXPECT_EQ(grid.to_occupancy_grid().data, (std::vector<int8_t>{-1, 12, 50, 70, 97, 12}));
}

TEST(MappingLogOdds, OccupancyRoundTripIsExactInsideClamps) {
  OccupancyGrid og;
  og.resolution = 0.05;
  og.width = 101;
  og.height = 1;
  for (int v = -1; v < 100; ++v) og.data.push_back(static_cast<int8_t>(v));
  const OccupancyGrid back = LogOddsGrid::from_occupancy_grid(og).to_occupancy_grid();
  for (int v = -1; v < 100; ++v) {
    const auto i = static_cast<std::size_t>(v + 1);
    const int expected = v == -1 ? -1 : std::clamp(v, 12, 97);
    EXPECT_EQ(back.data[i], expected) << "value " << v;
  }
}

TEST(MappingLogOdds, FromOccupancyGridRejectsBadInput) {
  OccupancyGrid og;
  og.resolution = 0.05;
  og.width = 2;
  og.height = 2;
  og.data = {0, 0, 0};
  EXPECT_THROW(LogOddsGrid::from_occupancy_grid(og), std::invalid_argument);
  og.data = {0, 0, 101, 0};
  try {
    (void)LogOddsGrid::from_occupancy_grid(og);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(0, 1)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("101"), std::string::npos) << e.what();
  }
  og.data = {0, 0, 0, 0};
  og.resolution = 0.0;
  EXPECT_THROW(LogOddsGrid::from_occupancy_grid(og), std::invalid_argument);
}

void expect_invalid(const LogOddsOptions& o, const std::string& field, const std::string& value) {
  try {
    o.validate();
    FAIL() << "no throw for " << field;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(value), std::string::npos) << what;
  }
}

TEST(MappingLogOdds, ValidateNamesFieldAndValue) {
  EXPECT_NO_THROW(LogOddsOptions{}.validate());
  LogOddsOptions o;
  o.p_hit = 0.4;
  expect_invalid(o, "p_hit", "0.4");
  o = {};
  o.p_hit = 0.5000001;  // logit * 1024 = 0.0004: rounds to no update
  expect_invalid(o, "p_hit", "0.5000001");
  o = {};
  o.p_miss = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(o, "p_miss", "nan");
  o = {};
  o.clamp_min_probability = 0.0;
  expect_invalid(o, "clamp_min_probability", "0");
  o = {};
  o.clamp_max_probability = 1.0 - 1e-15;  // logit 34.5 > int16 range
  expect_invalid(o, "clamp_max_probability", "0.999999");
  o = {};
  o.free_threshold = 0.05;  // below clamp_min 0.12: unreachable
  expect_invalid(o, "free_threshold", "0.05");
  o = {};
  o.occupied_threshold = 0.99;  // above clamp_max 0.97
  expect_invalid(o, "occupied_threshold", "0.99");
  EXPECT_THROW(LogOddsGrid(small_geometry(), o), std::invalid_argument);
}

TEST(MappingLogOdds, ApplyOncePerScanStamp) {
  LogOddsGrid grid(small_geometry());
  const LogOddsGrid::Stamp s1 = grid.begin_scan();
  EXPECT_TRUE(grid.apply_once(5, grid.hit_delta(), s1));
  EXPECT_FALSE(grid.apply_once(5, grid.miss_delta(), s1));
  EXPECT_EQ(grid.raw(5), 868);
  const LogOddsGrid::Stamp s2 = grid.begin_scan();
  EXPECT_NE(s1, s2);
  EXPECT_TRUE(grid.apply_once(5, grid.miss_delta(), s2));
  EXPECT_EQ(grid.raw(5), 868 - 415);
  EXPECT_EQ(grid.last_update(5), s2);
  // Stamp wrap-around: after 65535 scans the stamps restart, observed cells stay observed
  // and a fresh stamp still updates them.
  for (int k = 0; k < 70000; ++k) (void)grid.begin_scan();
  EXPECT_TRUE(grid.observed(5));
  const LogOddsGrid::Stamp s3 = grid.begin_scan();
  EXPECT_TRUE(grid.apply_once(5, grid.hit_delta(), s3));
  EXPECT_FALSE(grid.apply_once(5, grid.hit_delta(), s3));
  EXPECT_EQ(grid.raw(5), 868 - 415 + 868);
  EXPECT_FALSE(grid.observed(4));
  grid.reset();
  EXPECT_EQ(grid.observed_count(), 0U);
  EXPECT_EQ(grid.raw(5), 0);
}

}  // namespace
}  // namespace sensornet::mapping

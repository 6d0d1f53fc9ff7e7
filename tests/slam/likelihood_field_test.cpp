// ParticleMap's likelihood field on a hand-made grid: each cell holds
// round(255 * exp(-d^2 / (2 sigma^2))) for d the distance to the nearest occupied cell
// within field_radius cells (square reach), 0 beyond; it follows obstacles that appear and
// go; field() interpolates bilinearly between cell centres.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sensornet/slam/particle_map.hpp"

namespace sensornet::slam {
namespace {

constexpr double kRes = 0.05;

struct Cell {
  int x, y;
};

Point2D centre(Cell c) { return {(c.x + 0.5) * kRes, (c.y + 0.5) * kRes}; }

// Expected field value of cell (x, y) given the occupied cells (independent of the code:
// the distance to the nearest obstacle within the square reach).
uint8_t expected(int x, int y, const std::vector<Cell>& occupied, const MapModel& m) {
  double best = -1.0;
  for (const Cell& o : occupied) {
    if (std::abs(o.x - x) > m.field_radius || std::abs(o.y - y) > m.field_radius) continue;
    const double d = std::hypot(o.x - x, o.y - y) * m.resolution;
    const double v = std::exp(-d * d / (2.0 * m.field_sigma * m.field_sigma));
    best = std::max(best, v);
  }
  return best < 0.0 ? uint8_t{0} : static_cast<uint8_t>(std::lround(255.0 * best));
}

void expect_field(const ParticleMap& map, const std::vector<Cell>& occupied, const MapModel& m) {
  for (const Cell& o : occupied) ASSERT_TRUE(map.occupied(o.x, o.y)) << o.x << "," << o.y;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 30; ++x)
      EXPECT_EQ(int{map.field_cell(x, y)}, int{expected(x, y, occupied, m)}) << x << "," << y;
}

// From cell (0, 0) to A = (10, 10) and to B = (13, 15), each ending in a hit (the ray to B
// passes A's column at y = 11.3: it does not cross A).
const Cell kA{10, 10};
const Cell kB{13, 15};
const Point2D kFrom = centre({0, 0});

TEST(LikelihoodFieldGrid, CellsHoldTheGaussianOfTheDistanceToTheNearestObstacle) {
  const MapModel m;  // 5 cm cells, sigma 5 cm, radius 3 cells
  ParticleMap map(m);
  map.insert_rays(kFrom, {centre(kA), centre(kB)}, {1, 1});
  expect_field(map, {kA, kB}, m);
  // Hand-computed: on an obstacle 255; one cell off exp(-0.5) -> 155; diagonal exp(-1) ->
  // 94; two cells off exp(-2) -> 35; three exp(-4.5) -> 3; (3, 3) exp(-9) -> 0; four: 0.
  EXPECT_EQ(map.field_cell(10, 10), 255);
  EXPECT_EQ(map.field_cell(11, 10), 155);
  EXPECT_EQ(map.field_cell(11, 9), 94);
  EXPECT_EQ(map.field_cell(10, 8), 35);
  EXPECT_EQ(map.field_cell(7, 10), 3);
  EXPECT_EQ(map.field_cell(6, 10), 0);
  // Between A and B the nearer one counts: (12, 13) is sqrt(13) from A, sqrt(5) from B.
  EXPECT_EQ(map.field_cell(12, 13), std::lround(255.0 * std::exp(-5.0 / 2.0)));
}

TEST(LikelihoodFieldGrid, FieldIsBilinearBetweenCellCentres) {
  const MapModel m;
  ParticleMap map(m);
  map.insert_rays(kFrom, {centre(kA)}, {1});
  const Point2D a = centre(kA);
  EXPECT_DOUBLE_EQ(map.field(a.x, a.y), 1.0);
  EXPECT_NEAR(map.field(a.x + kRes, a.y), 155.0 / 255.0, 1e-12);
  EXPECT_NEAR(map.field(a.x + 0.5 * kRes, a.y), 0.5 * (255.0 + 155.0) / 255.0, 1e-12);
  EXPECT_NEAR(map.field(a.x + 0.5 * kRes, a.y + 0.5 * kRes),
              0.25 * (255.0 + 155.0 + 155.0 + 94.0) / 255.0, 1e-12);
  EXPECT_EQ(map.field(a.x + 10 * kRes, a.y), 0.0);
  EXPECT_EQ(map.field(-5.0, -5.0), 0.0);  // never touched
}

TEST(LikelihoodFieldGrid, FollowsAnObstacleThatGoes) {
  const MapModel m;
  ParticleMap map(m);
  map.insert_rays(kFrom, {centre(kA), centre(kB)}, {1, 1});
  // Two beams through A (ending beyond it, no hit): logit(0.7) - 2 logit(0.4) < logit(0.6).
  const Point2D beyond = centre({12, 12});
  map.insert_rays(kFrom, {beyond}, {0});
  EXPECT_TRUE(map.occupied(kA.x, kA.y));
  map.insert_rays(kFrom, {beyond}, {0});
  EXPECT_FALSE(map.occupied(kA.x, kA.y));
  expect_field(map, {kB}, m);
  // And comes back.
  map.insert_rays(kFrom, {centre(kA)}, {1});
  map.insert_rays(kFrom, {centre(kA)}, {1});
  expect_field(map, {kA, kB}, m);
}

TEST(LikelihoodFieldGrid, OtherSigmaAndRadius) {
  MapModel m;
  m.field_sigma = 0.1;
  m.field_radius = 5;
  ParticleMap map(m);
  map.insert_rays(kFrom, {centre(kA), centre(kB)}, {1, 1});
  expect_field(map, {kA, kB}, m);
  EXPECT_EQ(map.field_cell(10, 5), std::lround(255.0 * std::exp(-0.25 * 0.25 / 0.02)));
  EXPECT_EQ(map.field_cell(10, 4), 0);  // 6 cells below A, far from B
}

}  // namespace
}  // namespace sensornet::slam

// Copy-on-write maps, resampling and the motion model, against hand-computed cases.

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/slam/cow_tiles.hpp"
#include "sensornet/slam/motion_model.hpp"
#include "sensornet/slam/particle_map.hpp"
#include "sensornet/slam/resampling.hpp"

namespace sensornet::slam {
namespace {

TEST(CowTiles, AWriteNeverChangesAnotherCopy) {
  // Property test: random writes to random copies; every copy must always equal a
  // plain reference model of its own writes.
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> coord(-100, 100);
  std::uniform_int_distribution<int> value(-1000, 1000);
  std::vector<CowTiles<int>> maps(1);
  std::vector<std::map<std::pair<int, int>, int>> models(1);
  for (int op = 0; op < 20000; ++op) {
    const std::size_t m = std::uniform_int_distribution<std::size_t>(0, maps.size() - 1)(rng);
    if (op % 50 == 0 && maps.size() < 12) {  // a resampling: copy a map
      maps.push_back(maps[m]);
      models.push_back(models[m]);
      continue;
    }
    const int x = coord(rng);
    const int y = coord(rng);
    const int v = value(rng);
    maps[m].at(x, y) = v;
    models[m][{x, y}] = v;
  }
  for (std::size_t m = 0; m < maps.size(); ++m) {
    for (int y = -100; y <= 100; ++y) {
      for (int x = -100; x <= 100; ++x) {
        const auto it = models[m].find({x, y});
        ASSERT_EQ(maps[m].get(x, y), it == models[m].end() ? 0 : it->second)
            << m << " " << x << "," << y;
      }
    }
  }
}

TEST(CowTiles, CopyingSharesAndWritingClonesOneTile) {
  CowTiles<int> a;
  a.at(0, 0) = 1;
  a.at(100, 100) = 2;
  CowTiles<int> b = a;
  EXPECT_EQ(CowTiles<int>::distinct_tiles({&a, &b}), 2U);
  b.at(1, 1) = 3;  // same tile as (0, 0): only that tile is cloned
  EXPECT_EQ(CowTiles<int>::distinct_tiles({&a, &b}), 3U);
  EXPECT_EQ(a.get(1, 1), 0);
  EXPECT_EQ(b.get(0, 0), 1);
  EXPECT_EQ(b.private_tiles(), 1U);
}

TEST(ParticleMap, FieldFollowsObstaclesAddedAndRemoved) {
  MapModel model;
  ParticleMap map(model);
  // One ray ending at (1.025, 0.025): its end cell (20, 0) becomes an obstacle.
  map.insert_rays({0.025, 0.025}, {{1.025, 0.025}}, {1});
  EXPECT_TRUE(map.occupied(20, 0));
  EXPECT_EQ(map.field_cell(20, 0), 255);
  EXPECT_EQ(map.field_cell(21, 0), static_cast<uint8_t>(std::lround(255 * std::exp(-0.5))));
  EXPECT_EQ(map.field_cell(24, 0), 0);  // beyond the field radius
  EXPECT_NEAR(map.field(1.025, 0.025), 1.0, 1e-9);
  // Rays through the cell clear it again, and the field with it.
  for (int i = 0; i < 5; ++i) map.insert_rays({0.025, 0.025}, {{2.025, 0.025}}, {0});
  EXPECT_FALSE(map.occupied(20, 0));
  EXPECT_EQ(map.field_cell(20, 0), 0);
  EXPECT_EQ(map.field_cell(21, 0), 0);
}

TEST(Resampling, EffectiveSampleSizeOnHandCases) {
  EXPECT_DOUBLE_EQ(effective_sample_size({0.25, 0.25, 0.25, 0.25}), 4.0);
  EXPECT_DOUBLE_EQ(effective_sample_size({1.0, 0.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(effective_sample_size({0.5, 0.5, 0.0, 0.0}), 2.0);
  const auto w = normalise_log_weights({std::log(1.0), std::log(3.0)});
  EXPECT_NEAR(w[0], 0.25, 1e-15);
  EXPECT_NEAR(w[1], 0.75, 1e-15);
  // Huge log-weights do not overflow.
  const auto big = normalise_log_weights({-1e6, -1e6 + std::log(3.0)});
  EXPECT_NEAR(big[1], 0.75, 1e-9);
}

TEST(Resampling, LowVarianceKeepsTheCountAndCopiesInProportion) {
  const std::vector<double> w{0.5, 0.25, 0.125, 0.125};
  const auto idx = low_variance_resample(w, 0.1);
  ASSERT_EQ(idx.size(), 4U);
  // Targets 0.1, 0.35, 0.6, 0.85 against cumulative 0.5, 0.75, 0.875, 1.0.
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 0, 1, 2}));
  std::mt19937_64 rng(5);
  std::vector<double> many(100);
  for (auto& x : many) x = std::uniform_real_distribution<double>(0, 1)(rng);
  double sum = 0;
  for (double x : many) sum += x;
  for (auto& x : many) x /= sum;
  const auto out = low_variance_resample(many, 0.004);
  ASSERT_EQ(out.size(), 100U);
  std::vector<int> copies(100, 0);
  for (auto i : out) ++copies[i];
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_LE(std::abs(copies[i] - many[i] * 100.0), 1.0 + 1e-9) << i;
  }
  EXPECT_THROW(low_variance_resample(w, 0.3), std::invalid_argument);
}

TEST(MotionModel, DecomposeAndPredictAreInverse) {
  const Pose2D a{1.0, 2.0, 0.3};
  const Pose2D b{1.5, 2.7, -0.4};
  const OdometryDelta d = decompose(a, b);
  const Pose2D p = MotionModel::predict(a, d);
  EXPECT_NEAR(p.x, b.x, 1e-12);
  EXPECT_NEAR(p.y, b.y, 1e-12);
  EXPECT_NEAR(geometry::wrap_angle(p.theta - b.theta), 0.0, 1e-12);
  // The same relative motion from another pose: predict applies it in that frame.
  const Pose2D c{-3.0, 0.5, 1.2};
  const Pose2D q = MotionModel::predict(c, d);
  const Pose2D rel = geometry::between(c, q);
  const Pose2D want = geometry::between(a, b);
  EXPECT_NEAR(rel.x, want.x, 1e-12);
  EXPECT_NEAR(rel.y, want.y, 1e-12);
}

TEST(MotionModel, SampleSpreadMatchesTheModel) {
  MotionNoise noise{0.0, 0.0, 0.01, 0.0};  // translation noise only: sigma = 0.1 x trans
  MotionModel model(noise);
  const OdometryDelta d{0.0, 2.0, 0.0};
  std::mt19937_64 rng(9);
  double sum = 0;
  double sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = model.sample({}, d, rng).x;
    sum += x;
    sq += x * x;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sq / n - mean * mean);
  EXPECT_NEAR(mean, 2.0, 0.01);
  EXPECT_NEAR(sd, 0.2, 0.01);
}

}  // namespace
}  // namespace sensornet::slam

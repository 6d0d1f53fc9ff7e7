#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "sensornet/registration/point_grid_index.hpp"

namespace sensornet::registration {
namespace {

std::vector<Point2D> random_points(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Point2D> pts(n);
  for (auto& p : pts) p = {u(rng), u(rng)};
  return pts;
}

double sq(const Point2D& a, const Point2D& b) {
  return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

TEST(PointGridIndex, NearestMatchesBruteForce) {
  const auto pts = random_points(2000, 1);
  const PointGridIndex index(pts, 0.1);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  for (int q = 0; q < 2000; ++q) {
    const Point2D query{u(rng), u(rng)};
    const double max_d = 0.05 + 0.5 * (q % 4);
    double best = max_d * max_d;
    bool any = false;
    std::size_t best_i = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double d = sq(pts[i], query);
      if (d <= best) {
        best = d;
        best_i = i;
        any = true;
      }
    }
    const auto nn = index.nearest(query, max_d);
    ASSERT_EQ(nn.has_value(), any) << q;
    if (any) {
      EXPECT_DOUBLE_EQ(nn->squared_distance, best) << q;
      EXPECT_DOUBLE_EQ(sq(pts[nn->index], query), sq(pts[best_i], query));
    }
  }
}

TEST(PointGridIndex, KNearestMatchesBruteForce) {
  const auto pts = random_points(1000, 3);
  const PointGridIndex index(pts, 0.25);
  for (std::size_t q = 0; q < pts.size(); q += 7) {
    const auto nb = index.k_nearest(pts[q], 5, 0.6);
    std::vector<double> d;
    for (const auto& p : pts) {
      if (sq(p, pts[q]) <= 0.36) d.push_back(sq(p, pts[q]));
    }
    std::sort(d.begin(), d.end());
    ASSERT_EQ(nb.size(), std::min<std::size_t>(5, d.size()));
    ASSERT_FALSE(nb.empty());
    EXPECT_EQ(nb.front().index, q);  // itself first
    for (std::size_t k = 0; k < nb.size(); ++k) EXPECT_DOUBLE_EQ(nb[k].squared_distance, d[k]);
  }
}

TEST(PointGridIndex, EmptyAndInvalid) {
  const PointGridIndex empty({}, 0.1);
  EXPECT_FALSE(empty.nearest({0, 0}, 1.0).has_value());
  EXPECT_TRUE(empty.k_nearest({0, 0}, 3, 1.0).empty());
  EXPECT_THROW(PointGridIndex({}, 0.0), std::invalid_argument);
  // Negative coordinates land in their own cells (floor, not truncation).
  const PointGridIndex idx({{-0.05, -0.05}, {0.05, 0.05}}, 0.1);
  EXPECT_EQ(idx.nearest({-0.04, -0.04}, 0.02)->index, 0U);
}

// Points added one by one (the table grown many times over) give the same answers, to the
// index and the bit, as the index built from all of them.
TEST(PointGridIndex, AddedOneByOneIsTheSameIndex) {
  const auto pts = random_points(1500, 4);
  const PointGridIndex whole(pts, 0.1);
  PointGridIndex grown({}, 0.1);
  for (const auto& p : pts) grown.add(p);
  ASSERT_EQ(grown.points().size(), pts.size());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  for (int q = 0; q < 1000; ++q) {
    const Point2D query{u(rng), u(rng)};
    const auto a = whole.nearest(query, 0.4);
    const auto b = grown.nearest(query, 0.4);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (a) {
      EXPECT_EQ(a->index, b->index);
    }
    const auto ka = whole.k_nearest(query, 6, 0.5);
    const auto kb = grown.k_nearest(query, 6, 0.5);
    ASSERT_EQ(ka.size(), kb.size());
    for (std::size_t k = 0; k < ka.size(); ++k) EXPECT_EQ(ka[k].index, kb[k].index);
  }
}

// Points kilometres apart would need a table of billions of cells: the index falls back to
// a hash of the occupied cells, and still finds every point.
TEST(PointGridIndex, ScatteredPointsAreStillFound) {
  // Two near points (a table), then far ones one by one (the table given up on the way).
  std::vector<Point2D> pts = {{0.0, 0.0}, {0.05, 0.02}};
  PointGridIndex index(pts, 0.1);
  for (const Point2D& p :
       {Point2D{3.0, 2.0}, Point2D{1e4, -3e4}, Point2D{-2e5, 7e3}, Point2D{5e6, 5e6}}) {
    index.add(p);
    pts.push_back(p);
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto nb = index.nearest({pts[i].x + 0.01, pts[i].y}, 0.02);
    ASSERT_TRUE(nb.has_value()) << i;
    EXPECT_EQ(nb->index, i);
  }
  EXPECT_EQ(index.k_nearest({0.0, 0.0}, 5, 0.1).size(), 2U);
  EXPECT_THROW(index.add({std::nan(""), 0.0}), std::invalid_argument);
  EXPECT_EQ(index.points().size(), pts.size());  // nothing added by the bad call
}

}  // namespace
}  // namespace sensornet::registration

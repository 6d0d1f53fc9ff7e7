#include <gtest/gtest.h>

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

}  // namespace
}  // namespace sensornet::registration

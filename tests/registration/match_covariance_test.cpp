// registration::shaped_covariance: a match's covariance in the shape of its normal equations,
// scaled to the point model, capped where the points leave a direction free.

#include "sensornet/registration/match_covariance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sensornet/registration/icp.hpp"

namespace sensornet::registration {
namespace {

// Point-to-line ICP of a point set against itself: the normal equations at the answer.
std::array<double, 9> normal_matrix_of(const std::vector<Point2D>& points) {
  return icp_point_to_line(points, points, Pose2D{}).normal_matrix;
}

std::vector<Point2D> walls(bool end_walls) {
  std::vector<Point2D> p;
  for (int i = -100; i <= 100; ++i) {
    p.push_back({0.05 * i, -1.0});
    p.push_back({0.05 * i, 1.0});
  }
  if (end_walls) {
    for (int i = -19; i <= 19; ++i) {
      p.push_back({-5.0, 0.05 * i});
      p.push_back({5.0, 0.05 * i});
    }
  }
  return p;
}

TEST(MatchCovariance, ACorridorIsFreeAlongItsAxisAndPinnedAcrossIt) {
  MatchCovarianceModel m;
  m.point_variance = 0.05 * 0.05 / 12.0 * 16.0;
  m.max_translation_variance = 4.0;
  const auto corridor = shaped_covariance(normal_matrix_of(walls(false)), m);
  ASSERT_TRUE(corridor.has_value());
  // Along x the points say nothing: the cap (2 m sigma); across, millimetres.
  EXPECT_NEAR((*corridor)[0], 4.0, 0.4);
  EXPECT_LT((*corridor)[4], 1e-4);
  const auto room = shaped_covariance(normal_matrix_of(walls(true)), m);
  ASSERT_TRUE(room.has_value());
  EXPECT_LT((*room)[0], 1e-3);
  EXPECT_LT((*room)[4], 1e-4);
  // Symmetric, and the floors are added on the diagonal.
  EXPECT_DOUBLE_EQ((*room)[1], (*room)[3]);
  m.floor_translation_variance = 0.01;
  m.floor_rotation_variance = 0.02;
  const auto floored = shaped_covariance(normal_matrix_of(walls(true)), m);
  EXPECT_NEAR((*floored)[0] - (*room)[0], 0.01, 1e-12);
  EXPECT_NEAR((*floored)[8] - (*room)[8], 0.02, 1e-12);
}

TEST(MatchCovariance, NoUsableNormalEquationsGiveNothing) {
  const MatchCovarianceModel m{.point_variance = 1e-3};
  EXPECT_FALSE(shaped_covariance(std::array<double, 9>{}, m).has_value());
  std::array<double, 9> nan{};
  nan[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(shaped_covariance(nan, m).has_value());
}

}  // namespace
}  // namespace sensornet::registration

// OdometryBuffer: linear interpolation of position and shortest-way interpolation of the
// heading between the samples around t; stamps that do not advance are dropped and counted;
// nothing outside the samples held; samples older than keep_seconds before the newest go.

#include "sensornet/robot_node/odometry_buffer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sensornet::robot_node {
namespace {

TEST(OdometryBuffer, EmptyHasNothing) {
  OdometryBuffer b;
  EXPECT_FALSE(b.at(0.0).has_value());
  EXPECT_FALSE(b.newest().has_value());
  EXPECT_EQ(b.dropped(), 0U);
}

TEST(OdometryBuffer, InterpolatesBetweenSamples) {
  OdometryBuffer b;
  b.add(10.0, {0.0, 0.0, 0.0});
  b.add(11.0, {1.0, 2.0, 0.4});
  b.add(13.0, {1.0, 4.0, 0.0});
  const auto p = b.at(10.25);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x, 0.25, 1e-12);
  EXPECT_NEAR(p->y, 0.5, 1e-12);
  EXPECT_NEAR(p->theta, 0.1, 1e-12);
  // In the second, longer interval: a quarter of the way from 11 to 13.
  const auto q = b.at(11.5);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->x, 1.0, 1e-12);
  EXPECT_NEAR(q->y, 2.5, 1e-12);
  EXPECT_NEAR(q->theta, 0.3, 1e-12);
  // At a sample: that sample exactly; at the ends too.
  EXPECT_EQ(*b.at(11.0), (Pose2D{1.0, 2.0, 0.4}));
  EXPECT_EQ(*b.at(10.0), (Pose2D{0.0, 0.0, 0.0}));
  EXPECT_EQ(*b.at(13.0), (Pose2D{1.0, 4.0, 0.0}));
  EXPECT_EQ(*b.newest(), 13.0);
}

TEST(OdometryBuffer, HeadingInterpolatesTheShortWayAcrossPi) {
  OdometryBuffer b;
  b.add(0.0, {0.0, 0.0, M_PI - 0.1});
  b.add(1.0, {0.0, 0.0, -M_PI + 0.1});  // 0.2 rad further on, through +-pi
  const auto mid = b.at(0.5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(std::abs(mid->theta), M_PI, 1e-9);
  const auto q = b.at(0.25);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->theta, M_PI - 0.05, 1e-9);
  const auto r = b.at(0.75);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->theta, -M_PI + 0.05, 1e-9);
}

TEST(OdometryBuffer, QueriesBeforeOrAfterTheSamplesGiveNothing) {
  OdometryBuffer b;
  b.add(5.0, {1.0, 0.0, 0.0});
  EXPECT_EQ(*b.at(5.0), (Pose2D{1.0, 0.0, 0.0}));  // one sample: only its own time
  EXPECT_FALSE(b.at(4.999).has_value());
  EXPECT_FALSE(b.at(5.001).has_value());
  b.add(6.0, {2.0, 0.0, 0.0});
  EXPECT_FALSE(b.at(4.9).has_value());
  EXPECT_FALSE(b.at(6.1).has_value());  // no extrapolation
  EXPECT_NEAR(b.at(5.9)->x, 1.9, 1e-12);
}

TEST(OdometryBuffer, OutOfOrderAndDuplicateStampsAreDroppedAndCounted) {
  OdometryBuffer b;
  b.add(1.0, {1.0, 0.0, 0.0});
  b.add(2.0, {2.0, 0.0, 0.0});
  b.add(2.0, {9.0, 9.0, 1.0});  // duplicate stamp
  b.add(1.5, {9.0, 9.0, 1.0});  // older
  EXPECT_EQ(b.dropped(), 2U);
  EXPECT_EQ(*b.newest(), 2.0);
  EXPECT_EQ(*b.at(2.0), (Pose2D{2.0, 0.0, 0.0}));  // the first sample at 2.0 stays
  EXPECT_NEAR(b.at(1.5)->x, 1.5, 1e-12);           // and 1.5 is interpolated, not the late one
  EXPECT_NEAR(b.at(1.5)->y, 0.0, 1e-12);
  b.add(3.0, {3.0, 0.0, 0.0});
  EXPECT_EQ(b.dropped(), 2U);
  EXPECT_NEAR(b.at(2.5)->x, 2.5, 1e-12);
}

TEST(OdometryBuffer, NaNQueryGivesNothing) {
  OdometryBuffer b;
  b.add(5.0, {1.0, 0.0, 0.0});
  b.add(6.0, {2.0, 0.0, 0.0});
  EXPECT_FALSE(b.at(std::numeric_limits<double>::quiet_NaN()).has_value());
}

TEST(OdometryBuffer, NonFiniteStampsAreDropped) {
  // A NaN stamp compares false with everything: it must not slip past the order check
  // and poison the interpolation of the samples after it.
  OdometryBuffer b;
  b.add(0.0, {0.0, 0.0, 0.0});
  b.add(1.0, {1.0, 0.0, 0.0});
  b.add(std::numeric_limits<double>::quiet_NaN(), {5.0, 5.0, 0.0});
  b.add(2.0, {2.0, 0.0, 0.0});
  EXPECT_EQ(b.dropped(), 1U);
  const auto p = b.at(1.5);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x, 1.5, 1e-12);
  EXPECT_NEAR(p->y, 0.0, 1e-12);
}

TEST(OdometryBuffer, NonFinitePosesAreDropped) {
  // Found by fuzzing RobotCore (tests/fuzz/crashes/robot_core/): such a pose reached the back
  // end's pose graph, which threw.
  OdometryBuffer b;
  b.add(0.0, {0.0, 0.0, 0.0});
  b.add(0.5, {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});
  b.add(0.6, {0.0, std::numeric_limits<double>::infinity(), 0.0});
  b.add(0.7, {0.0, 0.0, -std::numeric_limits<double>::infinity()});
  b.add(1.0, {1.0, 0.0, 0.0});
  EXPECT_EQ(b.dropped(), 3U);
  const auto p = b.at(0.5);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x, 0.5, 1e-12);
}

TEST(OdometryBuffer, KeepsOnlyKeepSecondsBeforeTheNewest) {
  OdometryBuffer b(2.0);
  for (int i = 0; i <= 100; ++i) b.add(0.1 * i, {0.1 * i, 0.0, 0.0});  // 0 .. 10 s
  // Samples held: those no older than 10 - 2 = 8 s (8.0 itself is within the window).
  EXPECT_NEAR(b.at(8.05)->x, 8.05, 1e-9);
  EXPECT_NEAR(b.at(8.0 + 1e-9)->x, 8.0, 1e-8);
  EXPECT_FALSE(b.at(7.85).has_value());
  EXPECT_FALSE(b.at(1.0).has_value());
  EXPECT_NEAR(b.at(10.0)->x, 10.0, 1e-9);
  EXPECT_EQ(b.dropped(), 0U);
}

TEST(OdometryBuffer, KeepsTwoSamplesAcrossALongGap) {
  // After a gap longer than keep_seconds the last two samples still bracket the gap.
  OdometryBuffer b(1.0);
  b.add(0.0, {0.0, 0.0, 0.0});
  b.add(100.0, {10.0, 0.0, 0.0});
  const auto p = b.at(50.0);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x, 5.0, 1e-12);
  b.add(100.5, {10.5, 0.0, 0.0});
  EXPECT_FALSE(b.at(50.0).has_value());  // now 0.0 is more than 1 s older than the newest
  EXPECT_NEAR(b.at(100.25)->x, 10.25, 1e-12);
}

}  // namespace
}  // namespace sensornet::robot_node

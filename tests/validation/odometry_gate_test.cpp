// OdometryGate: steps a robot can make pass bit for bit; a glitch (10 km for 0.4 s) is
// rejected sample by sample and the reference stays the last good pose; a jump that
// persists is taken as a reset and re-anchored, so the path goes on without it.

#include "sensornet/validation/odometry_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sensornet::validation {
namespace {

constexpr double kDt = 0.02;  // 50 Hz odometry

TEST(OdometryGate, AStraightDrivePassesUntouched) {
  OdometryGate gate{InputBounds{}};
  for (int i = 0; i < 200; ++i) {
    const Pose2D p{0.01 * i, 0.001 * i, 0.002 * i + 3.1};  // 0.5 m/s, across +-pi
    const auto v = gate.admit(kDt * i, p);
    ASSERT_FALSE(v.rejection) << i << ": " << v.rejection->detail;
    EXPECT_EQ(v.pose, p);  // bit for bit
    EXPECT_FALSE(v.reset);
  }
  EXPECT_EQ(gate.resets(), 0U);
  // 0.01 m per 0.02 s step, allowed 10 m/s over 0.02 + 0.2 s: 0.01 / 2.2 of the bound.
  EXPECT_NEAR(gate.worst_step(), std::hypot(0.01, 0.001) / (10.0 * (kDt + 0.2)), 1e-12);
}

TEST(OdometryGate, AGlitchTo10KmIsRejectedAndTheDriveGoesOn) {
  OdometryGate gate{InputBounds{}};
  int rejected = 0;
  for (int i = 0; i < 100; ++i) {
    const double t = kDt * i;
    Pose2D p{0.01 * i, 0.0, 0.0};
    const bool glitch = t >= 1.0 && t < 1.4;  // 0.4 s at x = 10 km
    if (glitch) p.x = 10000.0;
    const auto v = gate.admit(t, p);
    if (glitch) {
      ASSERT_TRUE(v.rejection) << "glitch at " << t << " s passed";
      EXPECT_EQ(v.rejection->reason, "odometry.step");
      ++rejected;
    } else {
      ASSERT_FALSE(v.rejection) << "at " << t << " s: " << v.rejection->detail;
      EXPECT_EQ(v.pose, p);
    }
  }
  EXPECT_EQ(rejected, 20);
  EXPECT_EQ(gate.resets(), 0U);
  // The rejected steps are not the worst accepted one: the step back from the glitch is
  // 0.42 s of travel at 0.5 m/s, measured against 0.42 + 0.2 s at 10 m/s.
  EXPECT_NEAR(gate.worst_step(), (0.01 * 21) / (10.0 * (21 * kDt + 0.2)), 1e-9);
}

TEST(OdometryGate, ATurnFasterThanTheBoundIsRejected) {
  InputBounds b;
  b.max_turn_rate = 3.0;  // rad/s
  b.odometry_stamp_jitter = 0.0;
  OdometryGate gate{b};
  EXPECT_FALSE(gate.admit(0.0, {0.0, 0.0, 0.0}).rejection);
  EXPECT_FALSE(gate.admit(0.1, {0.0, 0.0, 0.29}).rejection);  // 0.3 rad allowed
  EXPECT_TRUE(gate.admit(0.2, {0.0, 0.0, 0.29 + 0.32}).rejection);
}

// Stamps are arrival times: the Intel log's driver stamps ODOM lines 0.1 ms apart whose
// headings differ by a 0.06 rad encoder step, 600 rad/s on their stamps.
TEST(OdometryGate, SamplesStampedCloserThanTheyWereTakenPass) {
  OdometryGate gate{InputBounds{}};
  EXPECT_FALSE(gate.admit(0.0, {0.0, 0.0, 0.0}).rejection);
  EXPECT_FALSE(gate.admit(0.0001, {0.001, 0.0, 0.0615}).rejection);
  EXPECT_FALSE(gate.admit(0.0002, {0.5, 0.0, 0.0615}).rejection);  // 0.2 s of 10 m/s: 2 m
  EXPECT_TRUE(gate.admit(0.0003, {3.0, 0.0, 0.0615}).rejection);
}

TEST(OdometryGate, APersistentJumpIsAResetReanchoredOnTheLastGoodPose) {
  InputBounds b;
  b.odometry_reset_after = 1.0;
  OdometryGate gate{b};
  // Driving along x at 0.5 m/s to x = 1 at t = 2; then the driver restarts and counts from
  // (500, 200) heading 1 rad, still driving at 0.5 m/s (a jump back to near the start would
  // be a step the speed bound allows after a tenth of a second).
  Pose2D last_good;
  for (int i = 0; i <= 100; ++i) {
    const auto v = gate.admit(kDt * i, {0.01 * i, 0.0, 0.0});
    ASSERT_FALSE(v.rejection);
    last_good = v.pose;
  }
  bool reset = false;
  double reset_at = 0.0;
  Pose2D after;
  for (int k = 1; k <= 150; ++k) {
    const double t = 2.0 + kDt * k;
    const double d = 0.01 * (k - 1);
    const auto v = gate.admit(t, {500.0 + d * std::cos(1.0), 200.0 + d * std::sin(1.0), 1.0});
    if (!reset && v.rejection) continue;
    ASSERT_FALSE(v.rejection) << "after the reset, at " << t << " s";
    if (v.reset) {
      reset = true;
      reset_at = t;
      // No motion across the reset: the raw pose is put where the last good one was.
      EXPECT_NEAR(v.pose.x, last_good.x, 1e-12);
      EXPECT_NEAR(v.pose.y, last_good.y, 1e-12);
    }
    after = v.pose;
  }
  ASSERT_TRUE(reset);
  EXPECT_NEAR(reset_at, 2.0 + kDt + 1.0, 1e-9);
  EXPECT_EQ(gate.resets(), 1U);
  // From there on the motion is the raw motion, turned onto the last good heading: 0.5 m/s
  // along x for the rest.
  EXPECT_NEAR(after.x - last_good.x, 0.5 * (2.0 + kDt * 150 - reset_at), 1e-9);
  EXPECT_NEAR(after.y, 0.0, 1e-9);
  EXPECT_NEAR(after.theta, 0.0, 1e-12);
}

TEST(OdometryGate, ScatteredGarbageNeverBecomesAReset) {
  InputBounds b;
  b.odometry_reset_after = 0.5;
  OdometryGate gate{b};
  ASSERT_FALSE(gate.admit(0.0, {0.0, 0.0, 0.0}).rejection);
  // Two seconds of samples jumping about (never two alike): all rejected, no reset.
  for (int i = 1; i <= 100; ++i) {
    const double far = 100.0 * ((i % 2 == 0) ? i : -i);
    const auto v = gate.admit(kDt * i, {far, -far, 0.0});
    EXPECT_TRUE(v.rejection) << i;
  }
  EXPECT_EQ(gate.resets(), 0U);
  EXPECT_FALSE(gate.admit(2.1, {0.1, 0.0, 0.0}).rejection);  // back where it was
}

}  // namespace
}  // namespace sensornet::validation

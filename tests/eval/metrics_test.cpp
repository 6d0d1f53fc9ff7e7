#include "sensornet/eval/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "eval_test_util.hpp"

namespace sensornet::eval {
namespace {

using testing::deg;
using testing::integrate;
using testing::kPi;
using testing::Step;

constexpr double kTight = 1e-9;

// A curvy, non-degenerate reference path.
std::vector<StampedPose> curvy_path() {
  std::vector<Step> steps;
  for (int i = 0; i < 40; ++i) steps.push_back({0.5, 0.0, 0.15 * std::sin(0.3 * i)});
  return integrate(steps);
}

TEST(EvalMetrics, WrapAngle) {
  EXPECT_NEAR(wrap_angle(deg(181.0)), deg(-179.0), kTight);
  EXPECT_NEAR(wrap_angle(deg(-181.0)), deg(179.0), kTight);
  EXPECT_NEAR(wrap_angle(deg(720.0 + 10.0)), deg(10.0), kTight);
  EXPECT_NEAR(std::abs(wrap_angle(kPi)), kPi, kTight);
}

TEST(EvalMetrics, IdenticalTrajectoriesHaveNoError) {
  const auto ref = curvy_path();
  const AteResult ate = compute_ate(ref, ref);
  EXPECT_EQ(ate.pairs, ref.size());
  EXPECT_NEAR(ate.alignment.theta, 0.0, kTight);
  EXPECT_NEAR(ate.alignment.tx, 0.0, kTight);
  EXPECT_NEAR(ate.alignment.ty, 0.0, kTight);
  EXPECT_NEAR(ate.rmse, 0.0, kTight);
  EXPECT_NEAR(ate.mean, 0.0, kTight);
  EXPECT_NEAR(ate.median, 0.0, kTight);
  EXPECT_NEAR(ate.max, 0.0, kTight);
  EXPECT_NEAR(ate.heading_rmse_deg, 0.0, kTight);
  EXPECT_EQ(ate.unaligned_rmse, 0.0);
  for (const std::size_t k : {1U, 10U, 40U}) {
    const RpeResult rpe = compute_rpe(ref, ref, k);
    EXPECT_EQ(rpe.pairs, ref.size() - k);
    EXPECT_EQ(rpe.trans_max, 0.0);
    EXPECT_EQ(rpe.rot_max_deg, 0.0);
    EXPECT_EQ(rpe.trans_rmse, 0.0);
  }
}

TEST(EvalMetrics, RigidTransformOfReferenceAlignsToZero) {
  const auto ref = curvy_path();
  const Rigid2 moved{deg(30.0), 5.0, -2.0};
  std::vector<StampedPose> est;
  for (const StampedPose& p : ref) est.push_back(moved.apply(p));

  const AteResult ate = compute_ate(est, ref);
  EXPECT_NEAR(ate.rmse, 0.0, kTight);
  EXPECT_NEAR(ate.max, 0.0, kTight);
  EXPECT_NEAR(ate.heading_rmse_deg, 0.0, 1e-7);
  // The alignment found is the inverse of the one applied.
  EXPECT_NEAR(ate.alignment.theta, deg(-30.0), kTight);
  const StampedPose back = ate.alignment.apply(moved.apply({0.0, 1.0, 2.0, 0.0}));
  EXPECT_NEAR(back.x, 1.0, kTight);
  EXPECT_NEAR(back.y, 2.0, kTight);
  // Without alignment the error is large (the path is moved by about 5 m).
  EXPECT_GT(ate.unaligned_rmse, 3.0);
  // RPE does not see a rigid transform at all.
  const RpeResult rpe = compute_rpe(est, ref, 1);
  EXPECT_NEAR(rpe.trans_max, 0.0, kTight);
  EXPECT_NEAR(rpe.rot_max_deg, 0.0, 1e-7);
}

TEST(EvalMetrics, KnownOffsetOnOnePoseGivesExactAte) {
  // Four reference points symmetric about the origin; est moves the first by d along +x.
  // By symmetry the best rotation is 0 (the summed cross product vanishes) and the best
  // translation is the centroid shift (-d/4, 0): the errors are 3d/4, d/4, d/4, d/4.
  const double d = 0.4;
  const std::vector<StampedPose> ref{{0, 1, 0, 0}, {1, -1, 0, 0}, {2, 0, 1, 0}, {3, 0, -1, 0}};
  std::vector<StampedPose> est = ref;
  est[0].x += d;
  const AteResult ate = compute_ate(est, ref);
  EXPECT_NEAR(ate.alignment.theta, 0.0, kTight);
  EXPECT_NEAR(ate.alignment.tx, -d / 4.0, kTight);
  EXPECT_NEAR(ate.alignment.ty, 0.0, kTight);
  EXPECT_NEAR(ate.rmse, d * std::sqrt(3.0) / 4.0, kTight);  // sqrt((9 + 1 + 1 + 1)/16 / 4) d
  EXPECT_NEAR(ate.max, 0.75 * d, kTight);
  EXPECT_NEAR(ate.mean, 0.375 * d, kTight);  // (3 + 1 + 1 + 1) / 16 d
  EXPECT_NEAR(ate.median, 0.25 * d, kTight);
  EXPECT_NEAR(ate.unaligned_rmse, d / 2.0, kTight);  // sqrt(d^2 / 4)
  EXPECT_NEAR(ate.heading_rmse_deg, 0.0, kTight);
}

TEST(EvalMetrics, OneWrongStepShowsInRpeK1) {
  // Constant velocity on an arc: every step 1 m ahead, turning 0.05 rad. The estimate
  // makes one wrong step (index 4): 0.3 m sideways too and 0.1 rad more turn. Its
  // relative-motion error is e = (1, 0, 0.05)^-1 (1, 0.3, 0.15): |t| = 0.3 m, 0.1 rad;
  // every other step is exact, since the error is in the step, not the poses after it.
  std::vector<Step> good(10, Step{1.0, 0.0, 0.05});
  std::vector<Step> bad = good;
  bad[4] = {1.0, 0.3, 0.15};
  const auto ref = integrate(good);
  const auto est = integrate(bad);

  const RpeResult rpe = compute_rpe(est, ref, 1);
  ASSERT_EQ(rpe.pairs, 10U);
  EXPECT_NEAR(rpe.trans_max, 0.3, kTight);
  EXPECT_NEAR(rpe.trans_mean, 0.03, kTight);
  EXPECT_NEAR(rpe.trans_rmse, std::sqrt(0.09 / 10.0), kTight);
  EXPECT_NEAR(rpe.rot_max_deg, 0.1 * 180.0 / kPi, kTight);
  EXPECT_NEAR(rpe.rot_mean_deg, 0.01 * 180.0 / kPi, kTight);
  EXPECT_NEAR(rpe.rot_rmse_deg, std::sqrt(0.01 / 10.0) * 180.0 / kPi, kTight);

  // Pairs (i, i+k): k = 10 leaves one (0, 10), which spans the wrong step; k = 50 none.
  const RpeResult rpe10 = compute_rpe(est, ref, 10);
  EXPECT_EQ(rpe10.pairs, 1U);
  EXPECT_NEAR(rpe10.rot_max_deg, 0.1 * 180.0 / kPi, kTight);
  EXPECT_GT(rpe10.trans_max, 0.3);  // the extra turn also swings the five steps after it
  EXPECT_EQ(compute_rpe(est, ref, 50).pairs, 0U);
  EXPECT_THROW(compute_rpe(est, ref, 0), std::invalid_argument);
}

TEST(EvalMetrics, HeadingWrapsAround) {
  // Same positions; headings +179 deg (ref) and -179 deg (est): 2 deg apart, not 358.
  std::vector<StampedPose> ref{{0, 0, 0, deg(179)}, {1, 1, 0, deg(179)}, {2, 1, 1, deg(179)}};
  std::vector<StampedPose> est = ref;
  for (auto& p : est) p.theta = deg(-179);
  AteResult ate = compute_ate(est, ref);
  EXPECT_NEAR(ate.alignment.theta, 0.0, kTight);
  EXPECT_NEAR(ate.heading_rmse_deg, 2.0, kTight);
  EXPECT_NEAR(ate.heading_max_deg, 2.0, kTight);
  // The same with whole turns added.
  for (auto& p : est) p.theta = deg(-179 + 720);
  ate = compute_ate(est, ref);
  EXPECT_NEAR(ate.heading_rmse_deg, 2.0, 1e-9);

  // RPE across the wrap: ref turns 179 -> -179 (+2 deg); est 179 -> 181 is the same turn,
  // est 179 -> 178 is 3 deg off.
  const std::vector<StampedPose> r2{{0, 0, 0, deg(179)}, {1, 0, 0, deg(-179)}};
  std::vector<StampedPose> e2{{0, 0, 0, deg(179)}, {1, 0, 0, deg(181)}};
  EXPECT_NEAR(compute_rpe(e2, r2, 1).rot_max_deg, 0.0, kTight);
  e2[1].theta = deg(178);
  EXPECT_NEAR(compute_rpe(e2, r2, 1).rot_max_deg, 3.0, kTight);
}

TEST(EvalMetrics, SizesMustMatchAndNotBeEmpty) {
  const std::vector<StampedPose> one{{0, 1, 2, 0}};
  const std::vector<StampedPose> two{{0, 1, 2, 0}, {1, 2, 2, 0}};
  const std::vector<StampedPose> none;
  EXPECT_THROW(compute_ate(one, two), std::invalid_argument);
  EXPECT_THROW(compute_ate(none, none), std::invalid_argument);
  EXPECT_THROW(compute_rpe(one, two, 1), std::invalid_argument);
  // One pair: translation only.
  const std::vector<StampedPose> moved{{0, 4, 6, 0.5}};
  const AteResult ate = compute_ate(moved, one);
  EXPECT_NEAR(ate.rmse, 0.0, kTight);
  EXPECT_NEAR(ate.alignment.theta, 0.0, kTight);
  EXPECT_NEAR(ate.heading_rmse_deg, 0.5 * 180.0 / kPi, kTight);
}

}  // namespace
}  // namespace sensornet::eval

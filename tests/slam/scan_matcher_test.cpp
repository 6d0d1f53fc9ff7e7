// The scan matcher against a particle map built in a simulated Intel lab: from
// perturbed starts it must return to the true pose.

#include "sensornet/slam/scan_matcher.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/sim/simulated_lidar.hpp"
#include "sensornet/slam/scan_preprocess.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::slam {
namespace {

const char* kIntel = SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz";

std::shared_ptr<sim::World> intel() {
  static auto w = worlds::world_from_carmen(kIntel);
  return w;
}

struct Fixture {
  Fixture() : map(MapModel{}) {
    sim::SimulatedLidar lidar(intel(), sim::DeviceModel::utm_30lx(), 1, {});
    // Map from three poses along the corridor, then match a scan from a fourth.
    for (double x : {0.0, 0.4, 0.8}) {
      const Pose2D pose{x, 0.0, 0.0};
      const ProcessedScan s = preprocess(lidar.scan_at(pose, Time::from_seconds(10 + x)), {});
      std::vector<Point2D> ends;
      for (const auto& e : s.ray_ends) ends.push_back(geometry::transform(pose, e));
      map.insert_rays({pose.x, pose.y}, ends, s.hit);
    }
    truth = {1.1, 0.05, 0.03};
    scan = preprocess(lidar.scan_at(truth, Time::from_seconds(20)), {});
  }
  ParticleMap map;
  Pose2D truth;
  ProcessedScan scan;
};

TEST(ScanMatcher, ConvergesToTheTruePoseFromPerturbedStarts) {
  Fixture f;
  ScanMatcher matcher(MatcherOptions{});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> dxy(0.0, 0.05);
  std::normal_distribution<double> dth(0.0, 0.02);
  int good = 0;
  double worst = 0.0;
  for (int i = 0; i < 50; ++i) {
    const Pose2D start{f.truth.x + dxy(rng), f.truth.y + dxy(rng), f.truth.theta + dth(rng)};
    const MatchResult m = matcher.match(f.map, f.scan.match_points, start);
    const double e = std::hypot(m.pose.x - f.truth.x, m.pose.y - f.truth.y);
    const double et = std::fabs(geometry::wrap_angle(m.pose.theta - f.truth.theta));
    worst = std::max(worst, e);
    good += e < 0.02 && et < 0.005;
  }
  std::printf("converged %d of 50, worst %.3f m\n", good, worst);
  EXPECT_GE(good, 48);
  EXPECT_GT(matcher.score(f.map, f.scan.match_points, f.truth), 0.5);
}

// MatchPrior: the climb maximises likelihood + prior. A prior far tighter than the
// scan's own precision holds the pose at its mean; one far wider leaves the match to the
// scan. 6 cm off the truth is within the climb's basin (the test above).
TEST(ScanMatcher, TightPriorHoldsThePoseAtItsMean) {
  Fixture f;
  ScanMatcher matcher(MatcherOptions{});
  const Pose2D start{f.truth.x + 0.06, f.truth.y - 0.03, f.truth.theta + 0.01};
  const MatchResult free = matcher.match(f.map, f.scan.match_points, start);
  EXPECT_LT(std::hypot(free.pose.x - f.truth.x, free.pose.y - f.truth.y), 0.02);
  const MatchPrior tight{start, 0.002, 0.0005};
  const MatchResult held = matcher.match(f.map, f.scan.match_points, start, &tight);
  const double from_mean = std::hypot(held.pose.x - start.x, held.pose.y - start.y);
  RecordProperty("tight_prior_from_mean_m", std::to_string(from_mean));
  EXPECT_LT(from_mean, 0.01);
  EXPECT_LT(std::fabs(geometry::wrap_angle(held.pose.theta - start.theta)), 0.003);
}

TEST(ScanMatcher, WidePriorLeavesTheMatchToTheScan) {
  Fixture f;
  ScanMatcher matcher(MatcherOptions{});
  const Pose2D start{f.truth.x + 0.06, f.truth.y - 0.03, f.truth.theta + 0.01};
  const MatchResult free = matcher.match(f.map, f.scan.match_points, start);
  const MatchPrior wide{start, 100.0, 100.0};
  const MatchResult m = matcher.match(f.map, f.scan.match_points, start, &wide);
  EXPECT_LT(std::hypot(m.pose.x - f.truth.x, m.pose.y - f.truth.y), 0.02);
  EXPECT_LT(std::hypot(m.pose.x - free.pose.x, m.pose.y - free.pose.y), 0.005);
}

// Wheels that slip in a turn misreport the heading by many of the motion model's sigmas
// (FR079's spins). The prior's Student-t heading term lets the scan's clear answer win;
// a Gaussian one, 12 sigmas out, holds the odometry's heading. Position stays held by
// its Gaussian term either way.
TEST(ScanMatcher, HeavyTailedHeadingPriorLetsAClearMatchOverruleASlippedHeading) {
  Fixture f;
  const Pose2D odometry{f.truth.x, f.truth.y, f.truth.theta + 0.12};
  const MatchPrior prior{odometry, 0.01, 0.01};
  MatcherOptions robust;
  robust.angular_search = 0.15;
  MatcherOptions gaussian = robust;
  gaussian.heading_prior_dof = 0.0;
  const MatchResult held =
      ScanMatcher(gaussian).match(f.map, f.scan.match_points, odometry, &prior);
  const MatchResult won = ScanMatcher(robust).match(f.map, f.scan.match_points, odometry, &prior);
  RecordProperty("gaussian_heading_error_rad",
                 std::to_string(geometry::wrap_angle(held.pose.theta - f.truth.theta)));
  RecordProperty("student_t_heading_error_rad",
                 std::to_string(geometry::wrap_angle(won.pose.theta - f.truth.theta)));
  EXPECT_GT(std::fabs(geometry::wrap_angle(held.pose.theta - f.truth.theta)), 0.05);
  EXPECT_LT(std::fabs(geometry::wrap_angle(won.pose.theta - f.truth.theta)), 0.005);
  EXPECT_LT(std::hypot(won.pose.x - f.truth.x, won.pose.y - f.truth.y), 0.02);
}

}  // namespace
}  // namespace sensornet::slam

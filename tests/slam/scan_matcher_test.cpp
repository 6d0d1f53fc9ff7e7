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

}  // namespace
}  // namespace sensornet::slam

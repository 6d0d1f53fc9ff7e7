// The registration pipeline (global search, ICP, quality gate) on simulated URG-04LX
// local maps in the Intel lab: accepted results are accurate, wrong ones are never
// accepted, guesses only narrow the search, and each check rejects what it should.

#include "sensornet/fusion/registration_pipeline.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "intel_sensor_fixtures.hpp"
#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::fusion {
namespace {

using testing::intel;
using testing::intel_world;
using testing::local_map;
using testing::trajectory_poses;
constexpr double kDeg = M_PI / 180.0;

const Registrar& registrar() {
  static const Registrar r(intel());
  return r;
}

double position_error(const Pose2D& a, const Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }
double heading_error(const Pose2D& a, const Pose2D& b) {
  return std::abs(geometry::wrap_angle(a.theta - b.theta));
}

TEST(RegistrationPipeline, AcceptedSensorsInTheIntelLabAreWithinFiftyMillimetresAndOneDegree) {
  const std::vector<Pose2D> poses = trajectory_poses(20);
  int accepted = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const OccupancyGrid map = local_map(intel_world(), poses[i], 31 + i);
    const RegistrationResult r = registrar().register_map(map);
    const double e = position_error(r.pose, poses[i]);
    const double et = heading_error(r.pose, poses[i]);
    std::printf(
        "%2zu: %s%s%s err %.1f mm %.2f deg score %.3f second %.3f overlap %.2f rms %.1f mm "
        "degeneracy %.3f sigma %.1f mm | search %.1f ms icp %.1f ms\n",
        i, r.accepted ? "accepted" : "rejected: ", r.accepted ? "" : r.detail.c_str(),
        r.accepted ? "" : "", 1e3 * e, et / kDeg, r.search_score, r.second_score, r.overlap,
        1e3 * r.rms, r.degeneracy, 1e3 * std::sqrt(std::max(r.covariance[0], r.covariance[4])),
        1e3 * r.search_seconds, 1e3 * r.icp_seconds);
    if (!r.accepted) continue;
    ++accepted;
    worst = std::max(worst, e);
    EXPECT_LE(e, 0.05) << "pose " << i;
    EXPECT_LE(et, 1.0 * kDeg) << "pose " << i;
  }
  std::printf("%d of %zu accepted, worst accepted error %.1f mm\n", accepted, poses.size(),
              1e3 * worst);
  EXPECT_GE(accepted, 15);
}

TEST(RegistrationPipeline, AGuessOffByHalfAMetreAndTenDegreesOnlyNarrowsTheSearch) {
  const std::vector<Pose2D> poses = trajectory_poses(6);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const OccupancyGrid map = local_map(intel_world(), poses[i], 71 + i);
    const Pose2D guess{poses[i].x + 0.35, poses[i].y - 0.35, poses[i].theta + 10 * kDeg};
    const RegistrationResult r = registrar().register_map(map, guess);
    if (!r.accepted) {
      std::printf("%zu rejected: %s\n", i, r.detail.c_str());
      continue;
    }
    EXPECT_LE(position_error(r.pose, poses[i]), 0.05) << i;
    EXPECT_LE(heading_error(r.pose, poses[i]), 1.0 * kDeg) << i;
  }
}

TEST(RegistrationPipeline, AWrongGuessWindowFindsNothingAcceptable) {
  const Pose2D truth = trajectory_poses(3)[1];
  const OccupancyGrid map = local_map(intel_world(), truth, 5);
  // 6 m away: the true pose is outside the window, so whatever is found there must fail.
  const RegistrationResult r =
      registrar().register_map(map, Pose2D{truth.x + 6.0, truth.y, truth.theta});
  EXPECT_FALSE(r.accepted && position_error(r.pose, truth) > 0.3) << r.detail;
  EXPECT_FALSE(r.accepted);
}

// A straight corridor with no features: anywhere along it fits as well as anywhere else.
OccupancyGrid corridor() {
  OccupancyGrid g;
  g.resolution = 0.05;
  g.width = 600;
  g.height = 80;
  g.data.assign(std::size_t{g.width} * g.height, OccupancyGrid::kFree);
  for (uint32_t x = 0; x < g.width; ++x) {
    for (uint32_t y : {20U, 21U, 58U, 59U}) g.data[y * g.width + x] = OccupancyGrid::kOccupied;
  }
  return g;
}

TEST(RegistrationPipeline, AFeaturelessCorridorIsNeverAccepted) {
  const OccupancyGrid world_grid = corridor();
  const auto world = std::make_shared<sim::World>(world_grid);
  const Registrar corridor_registrar(world_grid);
  for (double x : {8.0, 15.0, 22.0}) {
    const Pose2D truth{x, 2.0, 0.3};
    const RegistrationResult r = corridor_registrar.register_map(local_map(world, truth, 3));
    EXPECT_FALSE(r.accepted) << "x " << x;
    EXPECT_TRUE(r.reason == RejectReason::kAmbiguous || r.reason == RejectReason::kDegenerate ||
                r.reason == RejectReason::kUncertain)
        << r.detail;
    std::printf("corridor at x %.0f: %s (%s)\n", x, std::string(to_string(r.reason)).c_str(),
                r.detail.c_str());
  }
}

TEST(RegistrationPipeline, AnEmptyLocalMapIsRejectedForTooFewPoints) {
  OccupancyGrid empty;
  empty.resolution = 0.05;
  empty.width = empty.height = 100;
  empty.data.assign(10000, OccupancyGrid::kUnknown);
  const RegistrationResult r = registrar().register_map(empty);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason, RejectReason::kTooFewPoints);
  EXPECT_NE(r.detail.find("points 0"), std::string::npos) << r.detail;
}

TEST(RegistrationPipeline, OptionsNameTheBadField) {
  RegistrationOptions o;
  o.gate.min_overlap = 1.5;
  try {
    Registrar r(intel(), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_overlap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sensornet::fusion

namespace sensornet::fusion {
namespace {

// PCL's ICP and GICP as the refinement backend: wired through the same gate; ours stays
// the default for speed and the csm accuracy (docs/benchmarks.md, iii).
TEST(RegistrationPipeline, PclBackendsRegisterTheSameSensors) {
  for (IcpBackend backend : {IcpBackend::kPclIcp, IcpBackend::kPclGicp}) {
    if (!icp_backend_available(backend)) GTEST_SKIP() << "built without PCL";
    RegistrationOptions o;
    o.icp_backend = backend;
    const Registrar pcl(intel(), o);
    const std::vector<Pose2D> poses = trajectory_poses(6);
    int accepted = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const RegistrationResult r = pcl.register_map(local_map(intel_world(), poses[i], 31 + i));
      if (!r.accepted) {
        std::printf("%s pose %zu rejected: %s\n", std::string(to_string(backend)).c_str(), i,
                    r.detail.c_str());
        continue;
      }
      ++accepted;
      // A baseline: bounds twice ours (measured up to 57 mm where ours has <= 39 mm).
      EXPECT_LE(position_error(r.pose, poses[i]), 0.1) << to_string(backend) << " pose " << i;
      EXPECT_LE(heading_error(r.pose, poses[i]), 2.0 * kDeg) << to_string(backend) << " pose " << i;
    }
    EXPECT_GE(accepted, 4) << to_string(backend);
  }
}

}  // namespace
}  // namespace sensornet::fusion

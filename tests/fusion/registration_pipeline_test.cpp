// The registration pipeline (global search, ICP, quality gate) on simulated URG-04LX
// local maps in the Intel lab: accepted results are accurate, wrong ones are never
// accepted, guesses only narrow the search, and each check rejects what it should.

#include "sensornet/fusion/registration_pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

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

// The first of the spread-out poses that the full Intel map accepts, with its local map.
struct AcceptedSensor {
  Pose2D truth;
  OccupancyGrid map;
};
const AcceptedSensor& accepted_sensor() {
  static const AcceptedSensor a = [] {
    const std::vector<Pose2D> poses = trajectory_poses(20);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      OccupancyGrid map = local_map(intel_world(), poses[i], 31 + i);
      if (registrar().register_map(map).accepted) return AcceptedSensor{poses[i], map};
    }
    throw std::runtime_error("no pose accepted");
  }();
  return a;
}

int8_t& cell_at(OccupancyGrid& g, const Point2D& w) {
  const auto x = static_cast<std::size_t>(std::floor((w.x - g.origin.x) / g.resolution));
  const auto y = static_cast<std::size_t>(std::floor((w.y - g.origin.y) / g.resolution));
  return g.data.at(y * g.width + x);
}

TEST(RegistrationPipeline, ASensorWhoseSurroundingsAreNotMappedYetIsNotAccepted) {
  const AcceptedSensor& a = accepted_sensor();
  // The robot has not yet seen the farthest 15 % of the walls the sensor sees: every robot
  // cell in a ring beyond them is unknown.
  std::vector<double> ranges;
  for (const Point2D& p : registration::occupied_points(a.map))
    ranges.push_back(std::hypot(p.x, p.y));
  std::sort(ranges.begin(), ranges.end());
  const double r = ranges[ranges.size() * 85 / 100];
  OccupancyGrid robot = intel();
  for (uint32_t y = 0; y < robot.height; ++y) {
    for (uint32_t x = 0; x < robot.width; ++x) {
      const double d = std::hypot(robot.origin.x + (x + 0.5) * robot.resolution - a.truth.x,
                                  robot.origin.y + (y + 0.5) * robot.resolution - a.truth.y);
      if (d > r && d < r + 4.0) robot.data[y * robot.width + x] = -1;
    }
  }
  const RegistrationResult res = Registrar(robot).register_map(a.map);
  EXPECT_FALSE(res.accepted);
  EXPECT_EQ(res.reason, RejectReason::kUnmapped) << res.detail;
  EXPECT_GT(res.unmapped, 0.1);
  // The place is the right one; it is only not known well enough yet.
  EXPECT_LE(position_error(res.pose, a.truth), 0.05);
  // On the whole map the same sensor is accepted, with nearly nothing unmapped.
  const RegistrationResult full = registrar().register_map(a.map);
  EXPECT_TRUE(full.accepted) << full.detail;
  EXPECT_LE(full.unmapped, 0.05);
  EXPECT_LE(full.walls_in_free, 0.05);
  EXPECT_LE(full.seen_through, 0.05);
}

TEST(RegistrationPipeline, RobotWallsTheSensorLookedThroughRejectTheMatch) {
  const AcceptedSensor& a = accepted_sensor();
  // A wall across the sensor's view, a metre ahead of it, wherever both maps call the
  // ground free: the robot map says there is a wall where the sensor saw open floor.
  OccupancyGrid robot = intel();
  const OccupancyGrid& m = a.map;
  int drawn = 0;
  for (const double ahead : {1.0, 1.05}) {
    for (double s = -1.0; s <= 1.0; s += 0.025) {
      const Point2D local{ahead, s};
      const Point2D w = geometry::transform(a.truth, local);
      const Point2D in_map = geometry::transform(geometry::inverse(m.origin), local);
      const auto mx = static_cast<std::size_t>(std::floor(in_map.x / m.resolution));
      const auto my = static_cast<std::size_t>(std::floor(in_map.y / m.resolution));
      const int8_t seen = m.data.at(my * m.width + mx);
      int8_t& c = cell_at(robot, w);
      if (seen < 0 || seen > 25 || c != 0) continue;
      c = 100;
      ++drawn;
    }
  }
  ASSERT_GE(drawn, 30);  // the premise: open floor ahead in both maps
  const RegistrationResult res = Registrar(robot).register_map(a.map);
  EXPECT_FALSE(res.accepted);
  EXPECT_EQ(res.reason, RejectReason::kContradicted) << res.detail;
  EXPECT_GT(res.seen_through, 0.1);
  EXPECT_LE(position_error(res.pose, a.truth), 0.05);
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

// 30 m x 4 m of free floor in 5 cm cells.
OccupancyGrid open_floor() {
  OccupancyGrid g;
  g.resolution = 0.05;
  g.width = 600;
  g.height = 80;
  g.data.assign(std::size_t{g.width} * g.height, OccupancyGrid::kFree);
  return g;
}

// A straight corridor with no features: anywhere along it fits as well as anywhere else.
OccupancyGrid corridor() {
  OccupancyGrid g = open_floor();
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

TEST(RegistrationPipeline, TheScoreProfileCatchesACorridorSlideTheOtherChecksMiss) {
  // A corridor with a door jamb every 3 m (10 cm of wall standing 5 cm out; walls one cell
  // thick): ICP is pinned by the jambs near it, but the score cannot tell one jamb from
  // the next.
  OccupancyGrid g = open_floor();
  for (uint32_t x = 0; x < g.width; ++x) {
    g.data[20 * g.width + x] = OccupancyGrid::kOccupied;
    g.data[59 * g.width + x] = OccupancyGrid::kOccupied;
    if (x % 60 < 2) g.data[21 * g.width + x] = OccupancyGrid::kOccupied;
  }
  const auto world = std::make_shared<sim::World>(g);
  // Every other check that sees a corridor is off: no distinct second solution nearer than
  // 10 m, no degeneracy or covariance limit.
  RegistrationOptions o;
  o.search.second_min_distance = 10.0;
  o.gate.min_degeneracy = 0.0;
  o.gate.max_position_sigma = 1e3;
  o.gate.max_heading_sigma = 1e3;
  const Pose2D truth{15.0, 2.0, 0.0};
  const RegistrationResult r = Registrar(g, o).register_map(local_map(world, truth, 3), truth);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason, RejectReason::kSlides) << to_string(r.reason) << ": " << r.detail;
  EXPECT_GE(r.slide, 2.9);  // the next jamb along scores as well
  // The same options in the Intel lab's rooms: every accepted match is pinned within 0.2 m.
  const Registrar loose(intel(), o);
  const std::vector<Pose2D> poses = trajectory_poses(20);
  for (std::size_t i = 0; i < poses.size(); i += 2) {
    const RegistrationResult room = loose.register_map(local_map(intel_world(), poses[i], 31 + i));
    EXPECT_TRUE(room.accepted) << i << ": " << room.detail;
    EXPECT_LE(room.slide, 0.2) << i;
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

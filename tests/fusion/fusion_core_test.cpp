// fusion_server's core without DDS: sensors lock against the robot map, triggers fire
// when they should, a moved sensor is detected and placed again, and the state survives
// a restart through the state directory.

#include "sensornet/fusion/fusion_core.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "intel_sensor_fixtures.hpp"
#include "sensornet/fusion/fusion_state_store.hpp"
#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::fusion {
namespace {

using testing::intel;
using testing::intel_world;
using testing::local_map;
using testing::sensor_scans;
using testing::trajectory_poses;
constexpr double kDeg = M_PI / 180.0;

double position_error(const Pose2D& a, const Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }

struct Placed {
  std::string id;
  Pose2D truth;
};

std::vector<Placed> four_sensors() {
  const std::vector<Pose2D> p = trajectory_poses(8);
  return {{"s0", p[0]}, {"s1", p[2]}, {"s2", p[4]}, {"s3", p[6]}};
}

void feed_maps(FusionCore& core, const std::vector<Placed>& sensors, double t) {
  uint64_t seed = 1;
  for (const Placed& s : sensors)
    core.on_local_map(local_map(intel_world(), s.truth, seed++, 30, s.id), t);
}

TEST(FusionCore, SensorsLockWhenRegistrationsAgainstSuccessiveMapsAgree) {
  FusionCore core;
  const auto sensors = four_sensors();
  feed_maps(core, sensors, 0.0);
  // No robot map yet: the sensors are known, not tried.
  auto first = core.step(1.0);
  ASSERT_EQ(first.size(), 4U);
  for (const auto& e : first) EXPECT_EQ(e.state, RegistrationState::kUnregistered);
  EXPECT_EQ(core.registrations(), 0U);

  core.on_robot_map(intel(), 2.0);
  const auto tried = core.step(3.0);
  EXPECT_EQ(core.registrations(), 4U);
  const auto& by_trigger = core.registrations_by_trigger();
  EXPECT_EQ(by_trigger[static_cast<std::size_t>(Trigger::kFirst)], 4U);
  EXPECT_EQ(tried.size(), 4U);  // each is searching now
  int agreed_once = 0;
  for (const Placed& s : sensors) {
    const SensorRecord& r = core.sensors().at(s.id);
    EXPECT_EQ(r.last_trigger, Trigger::kFirst);
    EXPECT_EQ(r.state, RegistrationState::kSearching);  // one registration is not a lock
    if (r.last_result.accepted) {
      ++agreed_once;
      EXPECT_EQ(r.reason, "1 of 2 registrations against successive robot maps agree");
    }
  }
  // The gate sets aside the two corridor views (ambiguous along the corridor).
  EXPECT_GE(agreed_once, 2);
  // Nothing new: nothing is tried again, nothing is re-reported.
  EXPECT_TRUE(core.step(4.0).empty());
  EXPECT_EQ(core.registrations(), 4U);

  // A newer robot map: each sensor with one passed registration is asked again at once
  // (no retry period), and the second agrees.
  core.on_robot_map(intel(), 5.0);
  const auto changed = core.step(5.0);
  int locked = 0;
  for (const Placed& s : sensors) {
    const SensorRecord& r = core.sensors().at(s.id);
    const RegistrationResult& x = r.last_result;
    std::printf("%s: %s (%s) err %.1f mm score %.3f second %.3f overlap %.2f unmapped %.2f\n",
                s.id.c_str(), std::string(to_string(r.state)).c_str(), r.reason.c_str(),
                1e3 * position_error(x.pose, s.truth), x.search_score, x.second_score, x.overlap,
                x.unmapped);
    if (r.state != RegistrationState::kLocked) continue;
    ++locked;
    EXPECT_EQ(r.last_trigger, Trigger::kConfirm);
    EXPECT_EQ(r.reason, "2 registrations against successive robot maps agree");
    EXPECT_LE(position_error(r.estimate.pose, s.truth), 0.05) << s.id;
    EXPECT_LE(std::abs(geometry::wrap_angle(r.estimate.pose.theta - s.truth.theta)), 1.0 * kDeg);
    EXPECT_DOUBLE_EQ(*r.locked_at, 5.0);
  }
  EXPECT_EQ(locked, agreed_once);
  EXPECT_EQ(changed.size(), static_cast<std::size_t>(locked));
  // Only those that passed once were asked again, to confirm.
  EXPECT_EQ(by_trigger[static_cast<std::size_t>(Trigger::kConfirm)],
            static_cast<uint64_t>(agreed_once));
  EXPECT_EQ(core.registrations(), 4U + static_cast<uint64_t>(agreed_once));
}

// The Intel map inside a larger grid whose added border is observed free floor (the
// robot's map grew), everything in it moved by `shift`.
OccupancyGrid grown_and_moved(double pad, const Point2D& shift) {
  const OccupancyGrid& in = intel();
  const auto p = static_cast<uint32_t>(std::lround(pad / in.resolution));
  OccupancyGrid g = in;
  g.width = in.width + 2 * p;
  g.height = in.height + 2 * p;
  g.origin.x = in.origin.x + shift.x - p * in.resolution;
  g.origin.y = in.origin.y + shift.y - p * in.resolution;
  g.data.assign(static_cast<std::size_t>(g.width) * g.height, 0);
  for (uint32_t y = 0; y < in.height; ++y)
    for (uint32_t x = 0; x < in.width; ++x)
      g.data[static_cast<std::size_t>(y + p) * g.width + x + p] = in.data[y * in.width + x];
  return g;
}

TEST(FusionCore, ALockIsWithdrawnWhenTheGrownMapPutsTheSensorElsewhere) {
  // A whole map moved 3 m frees most of the last one's walls: a contradiction, held back
  // (the test after next). Here the moved map is taken at once, to see verification's own
  // withdrawal.
  FusionOptions o;
  o.local_map_change = 0.99;
  FusionCore core(o);
  const auto sensors = four_sensors();
  feed_maps(core, sensors, 0.0);
  core.on_robot_map(intel(), 1.0);
  core.step(1.0);
  core.on_robot_map(intel(), 11.0);
  core.step(11.0);
  std::vector<Placed> locked;
  for (const Placed& s : sensors)
    if (core.sensors().at(s.id).state == RegistrationState::kLocked) locked.push_back(s);
  ASSERT_GE(locked.size(), 2U);
  // The robot's map grows, and everything in it now lies 3 m further east: each lock is
  // checked over the whole map, and a place 3 m from it wins.
  core.on_robot_map(grown_and_moved(2.0, {3.0, 0.0}), 12.0);
  const auto withdrawn = core.step(12.0);
  EXPECT_EQ(withdrawn.size(), locked.size());
  for (const Placed& s : locked) {
    const SensorRecord& r = core.sensors().at(s.id);
    EXPECT_EQ(r.last_trigger, Trigger::kVerify);
    EXPECT_EQ(r.state, RegistrationState::kSearching);
    EXPECT_EQ(r.unlocks, 1U);
    EXPECT_EQ(r.reason.rfind("lock withdrawn: a registration against the grown map puts it 3", 0),
              0U)
        << r.reason;
  }
  EXPECT_EQ(core.global_map(12.0)->data.size(), grown_and_moved(2.0, {3.0, 0.0}).data.size());
  // The next grown map agrees with the new place: locked there.
  core.on_robot_map(grown_and_moved(4.0, {3.0, 0.0}), 13.0);
  core.step(13.0);
  for (const Placed& s : locked) {
    const SensorRecord& r = core.sensors().at(s.id);
    EXPECT_EQ(r.state, RegistrationState::kLocked) << s.id << ": " << r.reason;
    const Pose2D moved{s.truth.x + 3.0, s.truth.y, s.truth.theta};
    EXPECT_LE(position_error(r.estimate.pose, moved), 0.05) << s.id;
  }
}

TEST(FusionCore, AtTheEndLockedSensorsAreRefinedOnTheFinalRobotMap) {
  FusionOptions o;
  o.refine_period = 0.0;  // no periodic refinement: only refine_locked() follows the map
  o.lock_votes = 1;       // locks at once (agreement is the test above)
  FusionCore core(o);
  const auto sensors = four_sensors();
  feed_maps(core, sensors, 0.0);
  core.on_robot_map(intel(), 1.0);
  core.step(2.0);
  // The robot's map moves (a loop closure shifts its frame by 8 cm, 4 cm).
  OccupancyGrid moved = intel();
  moved.origin.x += 0.08;
  moved.origin.y -= 0.04;
  core.on_robot_map(moved, 3.0);
  EXPECT_TRUE(core.step(4.0).empty());  // no trigger fires for a locked sensor
  const uint64_t before = core.registrations();
  core.refine_locked(5.0);
  const auto changed = core.step(5.0);
  int refined = 0;
  for (const Placed& s : sensors) {
    const SensorRecord& r = core.sensors().at(s.id);
    if (r.state != RegistrationState::kLocked) continue;
    ++refined;
    const Pose2D shifted{s.truth.x + 0.08, s.truth.y - 0.04, s.truth.theta};
    EXPECT_LE(position_error(r.estimate.pose, shifted), 0.03) << s.id;
  }
  EXPECT_GE(refined, 2);
  EXPECT_EQ(core.registrations() - before, static_cast<uint64_t>(refined));
  EXPECT_EQ(changed.size(), static_cast<std::size_t>(refined));
  // Already on the current map: nothing to do.
  core.refine_locked(6.0);
  EXPECT_EQ(core.registrations() - before, static_cast<uint64_t>(refined));
}

// The registrations of one step run over threads; the results are applied in sensor
// order, so the state after each step is the same with one thread or several.
TEST(FusionCore, AnyNumberOfThreadsGivesTheSameLocks) {
  const auto sensors = four_sensors();
  auto run = [&](unsigned threads) {
    FusionOptions o;
    o.threads = threads;
    FusionCore core(o);
    feed_maps(core, sensors, 0.0);
    double t = 1.0;
    for (const Placed& s : sensors)
      for (const LaserScan& scan : sensor_scans(intel_world(), s.truth, 7, 60, s.id, 100.0))
        core.on_scan(scan, t += 0.01);
    std::vector<std::string> trace;
    for (int k = 0; k < 3; ++k) {
      core.on_robot_map(intel(), t += 1.0);
      for (const SensorPoseEstimate& e : core.step(t)) {
        char line[160];
        std::snprintf(line, sizeof line, "%d %s %s %.17g %.17g %.17g", k, e.sensor_id.c_str(),
                      std::string(to_string(e.state)).c_str(), e.pose.pose.x, e.pose.pose.y,
                      e.pose.pose.theta);
        trace.emplace_back(line);
      }
    }
    trace.push_back("registrations " + std::to_string(core.registrations()));
    return trace;
  };
  const auto one = run(1);
  EXPECT_GE(std::count_if(one.begin(), one.end(),
                          [](const std::string& l) { return l.find(" locked ") != l.npos; }),
            2);
  EXPECT_EQ(run(3), one);
  EXPECT_EQ(run(2), one);
}

// The scans registered on a robot map are the sensor's as of that map's stamp, so how
// many scans came after the map before the step (a live run, a replay at 10x, one as fast
// as possible) does not change the result. The same later scans stamped before the map do.
TEST(FusionCore, ScansStampedAfterTheRobotMapDoNotChangeItsRegistration) {
  const Placed s = four_sensors()[1];
  const Pose2D nudged{s.truth.x + 0.04, s.truth.y - 0.03, s.truth.theta + 0.6 * kDeg};
  OccupancyGrid map = intel();
  map.header.stamp = Time::from_seconds(120.0);
  auto registered = [&](double later_from) {
    FusionCore core;
    core.on_local_map(local_map(intel_world(), s.truth, 1, 30, s.id), 0.0);
    double t = 1.0;
    for (const LaserScan& scan : sensor_scans(intel_world(), s.truth, 2, 100, s.id, 100.0))
      core.on_scan(scan, t += 0.1);  // 20 kept (0.5 s apart), stamped 100-110 s
    if (later_from > 0.0) {
      for (const LaserScan& scan : sensor_scans(intel_world(), nudged, 3, 100, s.id, later_from))
        core.on_scan(scan, t += 0.1);
    }
    core.on_robot_map(map, t);
    core.step(t);
    const SensorRecord& r = core.sensors().at(s.id);
    EXPECT_EQ(r.attempts, 1U);
    return r.last_result.pose;
  };
  const Pose2D alone = registered(0.0);
  const Pose2D with_later = registered(121.0);    // after the map's stamp
  const Pose2D with_earlier = registered(110.5);  // before it: they are in the median
  EXPECT_EQ(with_later.x, alone.x);
  EXPECT_EQ(with_later.y, alone.y);
  EXPECT_EQ(with_later.theta, alone.theta);
  EXPECT_GT(std::hypot(with_earlier.x - alone.x, with_earlier.y - alone.y) +
                std::abs(with_earlier.theta - alone.theta),
            1e-4);
}

TEST(FusionCore, TriggersFireOnMotionOnGrowthAndPeriodically) {
  FusionOptions o;
  o.retry_period = 100.0;
  o.refine_period = 0.0;
  o.lock_votes = 1;
  FusionCore core(o);
  const Pose2D truth = trajectory_poses(8)[3];
  core.on_local_map(local_map(intel_world(), truth, 4, 30, "s"), 0.0);
  // A robot map that does not hold the sensor's surroundings: nothing within 8 m of it.
  OccupancyGrid partial = intel();
  for (uint32_t y = 0; y < partial.height; ++y) {
    for (uint32_t x = 0; x < partial.width; ++x) {
      const double wx = partial.origin.x + (x + 0.5) * partial.resolution;
      const double wy = partial.origin.y + (y + 0.5) * partial.resolution;
      if (std::hypot(wx - truth.x, wy - truth.y) < 8.0) partial.data[y * partial.width + x] = -1;
    }
  }
  core.on_robot_map(partial, 1.0);
  core.step(1.0);
  EXPECT_EQ(core.sensors().at("s").state, RegistrationState::kSearching)
      << core.sensors().at("s").last_result.detail << " at "
      << core.sensors().at("s").estimate.pose.x << " " << core.sensors().at("s").estimate.pose.y
      << " truth " << truth.x << " " << truth.y << " score "
      << core.sensors().at("s").last_result.search_score << " second "
      << core.sensors().at("s").last_result.second_score << " overlap "
      << core.sensors().at("s").last_result.overlap;
  EXPECT_EQ(core.sensors().at("s").last_trigger, Trigger::kFirst);
  // The same map again: no growth, no motion, not yet periodic -> nothing.
  core.on_robot_map(partial, 2.0);
  core.step(2.0);
  EXPECT_EQ(core.sensors().at("s").attempts, 1U) << to_string(core.sensors().at("s").last_trigger);
  // The sensor sees the robot pass: tried again.
  MotionEvent motion;
  motion.sensor_id = "s";
  core.on_motion(motion, 3.0);
  core.on_robot_map(partial, 3.0);
  core.step(3.5);
  EXPECT_EQ(core.sensors().at("s").attempts, 2U);
  EXPECT_EQ(core.sensors().at("s").last_trigger, Trigger::kMotion);
  // The robot maps the rest of the building: growth triggers, and the sensor locks. The
  // growth try searches only where it could newly be: within its view of the newly known
  // cells (the 8 m disc around it, mapped now).
  core.on_robot_map(intel(), 4.0);
  const auto window = core.growth_window(core.sensors().at("s"));
  ASSERT_TRUE(window.has_value());
  const double view = core.sensors().at("s").view_radius;
  EXPECT_GT(view, 2.0);
  EXPECT_LT(view, 6.0);  // the URG-04LX's 5.6 m, at most
  // The box of the known cells in that disc (clipped by the map's edge), widened by it.
  const OccupancyGrid& full = intel();
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (uint32_t y = 0; y < full.height; ++y) {
    for (uint32_t x = 0; x < full.width; ++x) {
      const double wx = full.origin.x + x * full.resolution;
      const double wy = full.origin.y + y * full.resolution;
      if (full.data[y * full.width + x] < 0 || partial.data[y * full.width + x] >= 0) continue;
      x0 = std::min(x0, wx);
      y0 = std::min(y0, wy);
      x1 = std::max(x1, wx + full.resolution);
      y1 = std::max(y1, wy + full.resolution);
    }
  }
  EXPECT_NEAR(window->center.x, 0.5 * (x0 + x1), 1e-9);
  EXPECT_NEAR(window->center.y, 0.5 * (y0 + y1), 1e-9);
  EXPECT_NEAR(window->x_half, 0.5 * (x1 - x0) + view, 1e-9);
  EXPECT_NEAR(window->y_half, 0.5 * (y1 - y0) + view, 1e-9);
  EXPECT_LT(x1 - x0, 16.1);  // the disc, not the building
  EXPECT_LT(y1 - y0, 16.1);
  EXPECT_GE(window->theta_half, M_PI);
  core.step(4.0);
  EXPECT_EQ(core.sensors().at("s").last_trigger, Trigger::kGrowth);
  EXPECT_EQ(core.sensors().at("s").state, RegistrationState::kLocked);
}

TEST(FusionCore, AMovedSensorIsDetectedAndPlacedAgain) {
  FusionOptions o;
  o.fit_check_period = 0.0;
  o.refine_period = 0.0;
  o.lock_votes = 1;
  FusionCore core(o);
  core.on_robot_map(intel(), 0.0);
  const std::vector<Pose2D> poses = trajectory_poses(10);
  const Pose2D before = poses[2], after = poses[8];
  core.on_local_map(local_map(intel_world(), before, 9, 30, "s"), 0.0);
  core.step(0.0);
  ASSERT_EQ(core.sensors().at("s").state, RegistrationState::kLocked)
      << core.sensors().at("s").last_result.detail;
  // Scans from where it stands still fit.
  double t = 1.0;
  for (const LaserScan& scan : sensor_scans(intel_world(), before, 10, 10, "s", t))
    core.on_scan(scan, t += 0.1);
  EXPECT_EQ(core.sensors().at("s").state, RegistrationState::kLocked);
  EXPECT_GT(core.sensors().at("s").last_fit, 0.8);
  // Someone carries it elsewhere; its published map still shows the old place.
  const auto moved = sensor_scans(intel_world(), after, 11, 40, "s", t);
  for (std::size_t i = 0; i < moved.size(); ++i) {
    core.on_scan(moved[i], t += 0.1);
    if (i + 1 == static_cast<std::size_t>(o.displaced_checks)) {
      EXPECT_EQ(core.sensors().at("s").state, RegistrationState::kDisplaced);
      const auto changed = core.step(t);
      ASSERT_EQ(changed.size(), 1U);
      EXPECT_EQ(changed[0].state, RegistrationState::kDisplaced);
      EXPECT_EQ(changed[0].reason.rfind("moved: ", 0), 0U) << changed[0].reason;
    }
  }
  core.step(t);
  const SensorRecord& r = core.sensors().at("s");
  EXPECT_EQ(r.state, RegistrationState::kLocked) << r.last_result.detail;
  EXPECT_EQ(r.displacements, 1U);
  EXPECT_LE(position_error(r.estimate.pose, after), 0.05);
}

// The Intel map mirrored left to right in the same grid: another building under the robot's
// map id (the mirror image of this one: every wall the same length, few in the same place).
OccupancyGrid mirrored() {
  OccupancyGrid g = intel();
  for (uint32_t y = 0; y < g.height; ++y)
    std::reverse(g.data.begin() + static_cast<long>(y) * g.width,
                 g.data.begin() + static_cast<long>(y + 1) * g.width);
  return g;
}

// Issue 17, contradictions. Two locked sensors on the robot map; a robot map under the same
// id that frees most of its walls (another building) is held back, and only when it persists
// is it taken, with every lock withdrawn and the reason said. A map that merely grew is taken
// at once.
TEST(FusionCore, ARobotMapThatContradictsTheLockedSensorsIsHeldBackThenTakenWithLocksWithdrawn) {
  FusionOptions o;
  o.fit_check_period = 0.0;
  o.refine_period = 0.0;
  o.lock_votes = 1;
  o.contradicting_maps = 3;
  FusionCore core(o);
  core.on_robot_map(intel(), 0.0);
  const std::vector<Pose2D> poses = trajectory_poses(10);
  const std::vector<Placed> sensors = {{"a", poses[2]}, {"b", poses[8]}};
  uint64_t seed = 20;
  for (const Placed& s : sensors)
    core.on_local_map(local_map(intel_world(), s.truth, seed++, 30, s.id), 0.0);
  core.step(0.0);
  double t = 1.0;
  for (const Placed& s : sensors) {
    ASSERT_EQ(core.sensors().at(s.id).state, RegistrationState::kLocked) << s.id;
    for (const LaserScan& scan : sensor_scans(intel_world(), s.truth, seed++, 3, s.id, t))
      core.on_scan(scan, t += 0.1);
  }
  core.on_robot_map(grown_and_moved(1.0, {0.0, 0.0}), t);  // grew: no contradiction
  EXPECT_EQ(core.robot_map_version(), 2U);
  EXPECT_EQ(core.robot_maps_held_back(), 0U);

  const OccupancyGrid moved = mirrored();
  core.on_robot_map(moved, t += 1.0);
  core.on_robot_map(moved, t += 1.0);
  EXPECT_EQ(core.robot_map_version(), 2U);  // held back twice
  EXPECT_EQ(core.robot_maps_held_back(), 2U);
  EXPECT_NE(core.robot_map_contradiction().find("walls of the current robot map it observes are "
                                                "free in it"),
            std::string::npos)
      << core.robot_map_contradiction();
  std::printf("held back: %s\n", core.robot_map_contradiction().c_str());
  for (const Placed& s : sensors)
    EXPECT_EQ(core.sensors().at(s.id).state, RegistrationState::kLocked);
  core.on_robot_map(moved, t += 1.0);  // the third in a row: taken
  EXPECT_EQ(core.robot_map_version(), 3U);
  for (const Placed& s : sensors) {
    const SensorRecord& r = core.sensors().at(s.id);
    EXPECT_EQ(r.unlocks, 1U) << s.id;
    EXPECT_EQ(r.state, RegistrationState::kSearching) << s.id;
    EXPECT_NE(r.reason.find("the robot map changed wholesale (3 maps in a row"), std::string::npos)
        << r.reason;
  }
  EXPECT_EQ(core.step(t).size(), 2U);  // both published, and tried again on the map taken
}

TEST(FusionCore, ALockedSensorsLocalMapThatChangedWholesaleWithdrawsItsLock) {
  FusionOptions o;
  o.refine_period = 0.0;
  o.lock_votes = 1;
  FusionCore core(o);
  core.on_robot_map(intel(), 0.0);
  const std::vector<Pose2D> poses = trajectory_poses(10);
  core.on_local_map(local_map(intel_world(), poses[2], 9, 30, "s"), 0.0);
  core.step(0.0);
  ASSERT_EQ(core.sensors().at("s").state, RegistrationState::kLocked);
  // The same place mapped again (another seed): no change.
  core.on_local_map(local_map(intel_world(), poses[2], 10, 30, "s"), 1.0);
  EXPECT_EQ(core.sensors().at("s").state, RegistrationState::kLocked);
  // Another place under its id.
  core.on_local_map(local_map(intel_world(), poses[8], 11, 30, "s"), 2.0);
  const SensorRecord& r = core.sensors().at("s");
  EXPECT_EQ(r.state, RegistrationState::kSearching);
  EXPECT_NE(r.reason.find("local map changed wholesale"), std::string::npos) << r.reason;
  const auto changed = core.step(3.0);
  ASSERT_FALSE(changed.empty());
  EXPECT_EQ(r.state, RegistrationState::kLocked) << r.reason;
  EXPECT_LE(position_error(r.estimate.pose, poses[8]), 0.05);
}

// Issue 17: a finite but absurd guess (1e30 m, or far outside the robot map) was accepted
// at load and killed fusion_server at the first registration. The search window is the
// robot map narrowed by the guess's, so such a guess leaves nothing to search: the sensor
// stays searching, the reason says the guess is outside the robot map (it said "score 0"),
// and the core carries on with the others.
TEST(FusionCore, AGuessFarOutsideTheRobotMapIsRejectedNotFatal) {
  FusionCore core;
  const auto sensors = four_sensors();
  core.set_guess("s0", {1e30, -1e30, 0.0});
  core.set_guess("s1", {5e3, 0.0, 0.0});
  feed_maps(core, sensors, 0.0);
  core.on_robot_map(intel(), 1.0);
  (void)core.step(2.0);
  core.on_robot_map(intel(), 3.0);
  (void)core.step(4.0);
  for (const char* id : {"s0", "s1"}) {
    const SensorRecord& r = core.sensors().at(id);
    EXPECT_EQ(r.state, RegistrationState::kSearching) << id;
    EXPECT_GE(r.attempts, 1U) << id;
    EXPECT_NE(r.reason.find("lies outside the robot map"), std::string::npos)
        << id << ": " << r.reason;
  }
  EXPECT_EQ(core.sensors().at("s2").state, RegistrationState::kLocked);
}

TEST(FusionCore, StateSurvivesARestartThroughTheStateDirectory) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sensornet-fusion-state-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  FusionOptions o;
  o.lock_votes = 1;
  FusionCore core(o);
  core.set_guess("s3", {1.0, 2.0, 0.5});
  feed_maps(core, four_sensors(), 0.0);
  core.on_robot_map(intel(), 0.0);
  core.step(1.0);
  save_state(dir, core.snapshot());

  const auto loaded = load_state(dir).sensors;
  const auto original = core.snapshot();
  ASSERT_EQ(loaded.size(), original.size());
  for (std::size_t i = 0; i < loaded.size(); ++i) {
    EXPECT_EQ(loaded[i].id, original[i].id);
    EXPECT_EQ(loaded[i].state, original[i].state);
    EXPECT_EQ(loaded[i].estimate, original[i].estimate);  // exact: YAML keeps 17 digits
    EXPECT_EQ(loaded[i].guess, original[i].guess);
    ASSERT_TRUE(loaded[i].map);
    EXPECT_EQ(loaded[i].map->data, original[i].map->data);
  }
  FusionCore resumed(o);
  resumed.restore(loaded, 10.0);
  resumed.on_robot_map(intel(), 10.0);
  const auto published = resumed.step(10.0);
  EXPECT_EQ(published.size(), 4U);  // every restored sensor is announced at once
  // Every one is registered on the first robot map: the locked ones to verify their lock
  // (which holds), the others to search.
  EXPECT_EQ(resumed.registrations(), loaded.size());
  for (const auto& p : loaded) {
    if (p.state != RegistrationState::kLocked) continue;
    const SensorRecord& r = resumed.sensors().at(p.id);
    EXPECT_EQ(r.last_trigger, Trigger::kVerify);
    EXPECT_EQ(r.state, RegistrationState::kLocked) << r.reason;
  }
  EXPECT_EQ(resumed.global_map(10.0)->data, core.global_map(10.0)->data);
  std::filesystem::remove_all(dir);
}

TEST(FusionCore, ADamagedStateFileIsNamed) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sensornet-fusion-bad-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "state.yaml");
    f << "format: sensornet-fusion-state-1\nsensors:\n  - {id: s9, state: locked, pose: [1, 2]}\n";
  }
  const LoadedState loaded = load_state(dir);
  EXPECT_TRUE(loaded.sensors.empty());
  ASSERT_EQ(loaded.problems.size(), 1U);
  EXPECT_NE(loaded.problems[0].find("s9"), std::string::npos) << loaded.problems[0];
  EXPECT_NE(loaded.problems[0].find("pose"), std::string::npos) << loaded.problems[0];
  std::filesystem::remove_all(dir);
}

TEST(FusionCore, TheGlobalMapHoldsTheLockedSensorsMaps) {
  FusionOptions o;
  o.lock_votes = 1;
  FusionCore core(o);
  feed_maps(core, four_sensors(), 0.0);
  EXPECT_FALSE(core.global_map(0.0));
  core.on_robot_map(intel(), 0.0);
  core.step(0.0);
  const OccupancyGrid g = *core.global_map(0.0);
  // Same lattice as the robot map; its walls reinforced where sensors saw them.
  EXPECT_GE(g.width, intel().width);
  std::size_t stronger = 0;
  const long ox = std::lround((intel().origin.x - g.origin.x) / g.resolution);
  const long oy = std::lround((intel().origin.y - g.origin.y) / g.resolution);
  for (uint32_t y = 0; y < intel().height; ++y) {
    for (uint32_t x = 0; x < intel().width; ++x) {
      const int8_t r = intel().data[y * intel().width + x];
      const int8_t v =
          g.data[static_cast<std::size_t>(y + oy) * g.width + static_cast<std::size_t>(x + ox)];
      if (r == 100 && v > 97) ++stronger;
    }
  }
  EXPECT_GT(stronger, 500U);
}

// Found by fuzzing FusionDriver (tests/fuzz/crashes/fusion_driver/): a rotated robot map was
// taken, and every global map after it threw in join_maps.
TEST(FusionCore, ARotatedRobotMapIsRefusedAndTheOneBeforeKept) {
  FusionCore core(FusionOptions{});
  core.on_robot_map(intel(), 0.0);
  OccupancyGrid rotated = intel();
  rotated.origin.theta = 0.1;
  EXPECT_THROW(core.on_robot_map(rotated, 1.0), std::invalid_argument);
  EXPECT_EQ(core.robot_map_version(), 1U);
  EXPECT_TRUE(core.global_map(1.0).has_value());
}

}  // namespace
}  // namespace sensornet::fusion

// Scan pre-processing: cutoff, invalid beams, decimation, and motion-distortion
// correction of a spinning lidar on a turning robot.

#include "sensornet/slam/scan_preprocess.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::slam {
namespace {

TEST(ScanPreprocess, CutoffInvalidBeamsAndDecimation) {
  LaserScan s;
  s.angle_min = 0.0F;
  s.angle_increment = static_cast<float>(M_PI / 2);
  s.range_min = 0.1F;
  s.range_max = 30.0F;
  const float inf = std::numeric_limits<float>::infinity();
  s.ranges = {1.0F, std::nanf(""), 20.0F, -1.0F, inf, 0.05F, 2.0F, 3.0F};
  PreprocessOptions o;
  o.range_cutoff = 15.0;
  o.match_decimation = 2;
  const ProcessedScan p = preprocess(s, o);
  // Beams 0, 2 (cropped to 15 m: free space only), 6 and 7 are used; 1 (NaN), 3 (<0),
  // 4 (no return) and 5 (closer than range_min) are not.
  ASSERT_EQ(p.ray_ends.size(), 4U);
  EXPECT_EQ(p.invalid_beams, 4U);
  EXPECT_EQ(p.cropped_beams, 1U);
  EXPECT_EQ(p.hit, (std::vector<uint8_t>{1, 0, 1, 1}));
  EXPECT_NEAR(p.ray_ends[1].x, -15.0, 1e-9);  // beam 2 points along -x
  // Returns 0, 6, 7 -> every second one is matched: 0 and 7.
  ASSERT_EQ(p.match_points.size(), 2U);
  EXPECT_NEAR(p.match_points[0].x, 1.0, 1e-9);
  EXPECT_NEAR(p.match_points[1].y, -3.0, 1e-6);  // beam 7 points along -y
}

Pose2D pose_at(const robot_sim::SimulatedRobot& robot, double t) {
  return robot.true_pose_at(Time::from_seconds(t));
}

// Found by fuzzing RobotCore (tests/fuzz/crashes/robot_core/): beams at an angle that is not
// finite put NaN points into the maps and the matcher's cell arithmetic.
TEST(ScanPreprocess, BeamsAtAnAngleThatIsNotFiniteAreInvalid) {
  LaserScan s;
  s.angle_min = std::numeric_limits<float>::quiet_NaN();
  s.angle_increment = 0.1F;
  s.range_max = 30.0F;
  s.ranges = {1.0F, 2.0F};
  EXPECT_TRUE(preprocess(s, PreprocessOptions{}).ray_ends.empty());
  EXPECT_EQ(preprocess(s, PreprocessOptions{}).invalid_beams, 2U);
  s.angle_min = 0.0F;
  s.angle_increment = std::numeric_limits<float>::infinity();
  const ProcessedScan p = preprocess(s, PreprocessOptions{});
  EXPECT_TRUE(p.ray_ends.empty());  // 0 x infinity is NaN too
  EXPECT_EQ(p.invalid_beams, 2U);
}

TEST(ScanPreprocess, MotionCorrectionPutsEveryBeamWhereItReallyHit) {
  auto world = worlds::world_from_carmen(SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz");
  robot_sim::SimRobotOptions ro;
  ro.world = world;
  // A turn on the spot at the first waypoint (1 rad/s), then a straight run.
  ro.waypoints = {{0.6, 0.0}, {0.6, 0.8}, {2.0, 0.8}};
  ro.initial_heading = 0.0;
  ro.distortion = true;
  ro.lidar_noise = false;
  ro.noise = robot_sim::OdometryNoise::none();
  robot_sim::SimulatedRobot robot(ro);
  int checked = 0;
  while (auto step = robot.next()) {
    if (step->kind != robot_sim::StepKind::kScan) continue;
    const LaserScan& scan = step->scan;
    const double t0 = scan.header.stamp.seconds();
    const Pose2D start = pose_at(robot, t0);
    const Pose2D end =
        pose_at(robot, t0 + double{scan.time_increment} * static_cast<double>(scan.ranges.size()));
    if (std::fabs(geometry::wrap_angle(end.theta - start.theta)) < 0.01) continue;  // not turning
    const std::function<Pose2D(double)> odometry_at = [&](double t) { return pose_at(robot, t); };
    PreprocessOptions o;
    o.match_decimation = 1;
    o.range_cutoff = 100.0;
    const ProcessedScan corrected = preprocess(scan, o, odometry_at);
    const ProcessedScan raw = preprocess(scan, o);
    ASSERT_TRUE(corrected.motion_corrected);
    ASSERT_EQ(corrected.ray_ends.size(), raw.ray_ends.size());
    // Compare the last usable beams with where they truly hit: the beam fired at its
    // own time from the pose of that time.
    double worst_corrected = 0.0;
    double worst_raw = 0.0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      const double r = scan.ranges[i];
      if (!std::isfinite(r) || r < 0.05 || r >= double{scan.range_max}) continue;
      const double a =
          double{scan.angle_min} + static_cast<double>(i) * double{scan.angle_increment};
      const Pose2D at = pose_at(robot, t0 + static_cast<double>(i) * double{scan.time_increment});
      const Point2D truth = geometry::transform(at, {r * std::cos(a), r * std::sin(a)});
      const Point2D c = geometry::transform(start, corrected.ray_ends[k]);
      const Point2D u = geometry::transform(start, raw.ray_ends[k]);
      worst_corrected = std::max(worst_corrected, std::hypot(c.x - truth.x, c.y - truth.y));
      worst_raw = std::max(worst_raw, std::hypot(u.x - truth.x, u.y - truth.y));
      ++k;
    }
    EXPECT_LT(worst_corrected, 1e-3);
    EXPECT_GT(worst_raw, 0.03) << "a scan turning at 1 rad/s is visibly distorted";
    if (++checked == 5) break;
  }
  EXPECT_EQ(checked, 5);
}

}  // namespace
}  // namespace sensornet::slam

// MotionDetector on a hand-made local map: a free room closed by a one-cell wall at x = 2 m
// (beyond it: never observed). A scan of the static room gives no event, with or without
// range noise of the URG-04LX's size (+-3 % of range); an object in the free room gives an
// event at its bearing and range, in the map's frame.

#include "sensornet/sensor_node/motion_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>

namespace sensornet::sensor_node {
namespace {

constexpr double kWallX = 2.0;  // m: the wall's near face (cells [2.00, 2.05))
constexpr double kRes = 0.05;
constexpr std::size_t kBeams = 91;  // -45 .. +45 deg, 1 deg apart
constexpr double kDeg = M_PI / 180.0;

mapping::LogOddsGrid room_map() {
  mapping::LogOddsGrid map(mapping::GridGeometry(kRes, {-3.0, -3.0, 0.0}, 120, 120));
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 120; ++x) {
      const mapping::CellIndex c{x, y};
      const double cx = map.geometry().cell_center(c).x;
      if (cx < kWallX) {
        map.set_probability(c, 0.12);  // free
      } else if (cx < kWallX + kRes) {
        map.set_probability(c, 0.97);  // the wall
      }
    }
  }
  return map;
}

LaserScan empty_scan() {
  LaserScan s;
  s.header.stamp = Time::from_seconds(12.5);
  s.header.frame_id = "laser";
  s.sensor_id = "s7";
  s.angle_min = static_cast<float>(-45 * kDeg);
  s.angle_increment = static_cast<float>(kDeg);
  s.range_min = 0.02F;
  s.range_max = 5.6F;
  s.ranges.assign(kBeams, std::numeric_limits<float>::infinity());
  return s;
}

double beam_angle(const LaserScan& s, std::size_t i) {
  return double{s.angle_min} + static_cast<double>(i) * double{s.angle_increment};
}

// The static room from the lidar at the origin facing +x: every beam ends on the wall.
LaserScan wall_scan() {
  LaserScan s = empty_scan();
  for (std::size_t i = 0; i < kBeams; ++i) {
    s.ranges[i] = static_cast<float>(kWallX / std::cos(beam_angle(s, i)));
  }
  return s;
}

// Range to a disc (centre c, radius rad) along the beam from `from` at world angle a.
std::optional<double> disc_range(const Point2D& from, double a, const Point2D& c, double rad) {
  const double dx = c.x - from.x, dy = c.y - from.y;
  const double along = dx * std::cos(a) + dy * std::sin(a);
  const double across2 = dx * dx + dy * dy - along * along;
  if (along <= 0.0 || across2 > rad * rad) return std::nullopt;
  return along - std::sqrt(rad * rad - across2);
}

// wall_scan() with a disc in the room (lidar at `pose`, disc in world coordinates).
LaserScan scan_with_disc(const Pose2D& pose, const Point2D& centre, double rad,
                         std::vector<std::size_t>* hit_beams) {
  LaserScan s = empty_scan();
  for (std::size_t i = 0; i < kBeams; ++i) {
    const double a = pose.theta + beam_angle(s, i);
    // Range to the wall x = kWallX from the pose along world angle a.
    double r = (kWallX - pose.x) / std::cos(a);
    if (const auto d = disc_range({pose.x, pose.y}, a, centre, rad); d && *d < r) {
      r = *d;
      if (hit_beams != nullptr) hit_beams->push_back(i);
    }
    s.ranges[i] = static_cast<float>(r);
  }
  return s;
}

TEST(MotionDetector, StaticSceneGivesNoEvent) {
  const auto map = room_map();
  MotionDetector detector({});
  std::vector<uint8_t> moving;
  EXPECT_FALSE(detector.detect(map, wall_scan(), {0.0, 0.0, 0.0}, &moving).has_value());
  ASSERT_EQ(moving.size(), kBeams);
  for (std::size_t i = 0; i < kBeams; ++i) EXPECT_EQ(moving[i], 0) << "beam " << i;
}

TEST(MotionDetector, RangeNoiseWithinTheSensorSpecDoesNotTrigger) {
  // URG-04LX: +-3 % of range beyond 1 m (the longest beam here is 2.83 m: +-85 mm).
  const auto map = room_map();
  MotionDetector detector({});
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  for (int k = 0; k < 50; ++k) {
    LaserScan s = wall_scan();
    for (auto& r : s.ranges) r = static_cast<float>(double{r} * (1.0 + u(rng)));
    std::vector<uint8_t> moving;
    EXPECT_FALSE(detector.detect(map, s, {0.0, 0.0, 0.0}, &moving).has_value()) << "scan " << k;
    for (std::size_t i = 0; i < kBeams; ++i)
      EXPECT_EQ(moving[i], 0) << "scan " << k << " beam " << i;
  }
  // The worst case: every return 3 % short, then 3 % long.
  for (const double f : {0.97, 1.03}) {
    LaserScan s = wall_scan();
    for (auto& r : s.ranges) r = static_cast<float>(double{r} * f);
    EXPECT_FALSE(detector.detect(map, s, {0.0, 0.0, 0.0}).has_value()) << "factor " << f;
  }
}

TEST(MotionDetector, ObjectEnteringViewGivesAnEventAtItsBearingAndRange) {
  const auto map = room_map();
  MotionDetector detector({});
  const Point2D centre{1.2, 0.4};
  const double rad = 0.1;
  std::vector<std::size_t> hit;
  const LaserScan s = scan_with_disc({0.0, 0.0, 0.0}, centre, rad, &hit);
  ASSERT_GE(hit.size(), 5U);  // ~9 beams: 2 * asin(0.1 / 1.26) = 9.1 deg
  std::vector<uint8_t> moving;
  const auto e = detector.detect(map, s, {0.0, 0.0, 0.0}, &moving);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->point_count, hit.size());
  ASSERT_EQ(e->points.size(), hit.size());
  for (std::size_t i = 0; i < kBeams; ++i) {
    const bool on_disc = std::find(hit.begin(), hit.end(), i) != hit.end();
    EXPECT_EQ(moving[i], on_disc ? 1 : 0) << "beam " << i;
  }
  // Every point on the disc's near surface (float ranges: within 0.1 mm).
  for (const Point2D& p : e->points) {
    EXPECT_NEAR(std::hypot(p.x - centre.x, p.y - centre.y), rad, 1e-4);
  }
  // Bearing of the centroid: that of the disc (within half a beam); range: the near side.
  const double bearing = std::atan2(e->centroid.y, e->centroid.x);
  EXPECT_NEAR(bearing, std::atan2(centre.y, centre.x), 0.5 * kDeg);
  const double range = std::hypot(e->centroid.x, e->centroid.y);
  const double to_centre = std::hypot(centre.x, centre.y);
  EXPECT_GT(range, to_centre - rad);
  EXPECT_LT(range, to_centre);
  // The region bounds the points and lies within the disc's bounding box.
  EXPECT_LE(e->region_min.x, e->region_max.x);
  EXPECT_GE(e->region_min.x, centre.x - rad - 1e-4);
  EXPECT_LE(e->region_max.x, centre.x + rad + 1e-4);
  EXPECT_GE(e->region_min.y, centre.y - rad - 1e-4);
  EXPECT_LE(e->region_max.y, centre.y + rad + 1e-4);
  for (const Point2D& p : e->points) {
    EXPECT_GE(p.x, e->region_min.x);
    EXPECT_LE(p.x, e->region_max.x);
    EXPECT_GE(p.y, e->region_min.y);
    EXPECT_LE(p.y, e->region_max.y);
  }
  EXPECT_EQ(e->sensor_id, "s7");
  EXPECT_EQ(e->header, s.header);
}

TEST(MotionDetector, EventIsInTheMapFrameForARotatedAndShiftedLidar) {
  // Lidar at (0.5, -1.0) facing 60 deg; the disc at (1.0, 0.0) in the world is at
  // bearing atan2(1.0, 0.5) - 60 deg = 3.4 deg in the lidar's frame, inside its view.
  const auto map = room_map();
  MotionDetector detector({});
  const Pose2D pose{0.5, -1.0, 60 * kDeg};
  const Point2D centre{1.0, 0.0};
  std::vector<std::size_t> hit;
  const LaserScan s = scan_with_disc(pose, centre, 0.1, &hit);
  ASSERT_GE(hit.size(), 5U);
  const auto e = detector.detect(map, s, pose);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->point_count, hit.size());
  for (const Point2D& p : e->points) {
    EXPECT_NEAR(std::hypot(p.x - centre.x, p.y - centre.y), 0.1, 1e-4);
  }
  EXPECT_NEAR(std::atan2(e->centroid.y - pose.y, e->centroid.x - pose.x),
              std::atan2(centre.y - pose.y, centre.x - pose.x), 0.5 * kDeg);
}

TEST(MotionDetector, FewerPointsThanMinPointsGiveNoEvent) {
  const auto map = room_map();
  // A thin post hit by exactly two beams: at bearing 0 and 1 deg, range 1 m.
  LaserScan s = wall_scan();
  s.ranges[45] = 1.0F;
  s.ranges[46] = 1.0F;
  MotionDetectorOptions o;
  o.min_points = 3;
  std::vector<uint8_t> moving;
  EXPECT_FALSE(MotionDetector(o).detect(map, s, {0.0, 0.0, 0.0}, &moving).has_value());
  // Still flagged beam by beam.
  EXPECT_EQ(moving[45], 1);
  EXPECT_EQ(moving[46], 1);
  o.min_points = 2;
  const auto e = MotionDetector(o).detect(map, s, {0.0, 0.0, 0.0});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->point_count, 2U);
  EXPECT_NEAR(e->points[0].x, 1.0, 1e-6);
  EXPECT_NEAR(e->points[0].y, 0.0, 1e-6);
  EXPECT_NEAR(e->points[1].x, std::cos(kDeg), 1e-6);
  EXPECT_NEAR(e->points[1].y, std::sin(kDeg), 1e-6);
}

TEST(MotionDetector, PointsBeyondTheRangeCutoffAreIgnored) {
  const auto map = room_map();
  LaserScan s = wall_scan();
  for (std::size_t i = 40; i < 50; ++i) s.ranges[i] = 1.5F;  // an object at 1.5 m
  MotionDetectorOptions o;
  o.range_cutoff = 1.4;
  EXPECT_FALSE(MotionDetector(o).detect(map, s, {0.0, 0.0, 0.0}).has_value());
  o.range_cutoff = 1.6;
  const auto e = MotionDetector(o).detect(map, s, {0.0, 0.0, 0.0});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->point_count, 10U);
}

TEST(MotionDetector, PointsInUnobservedGroundAreNotMotion) {
  // A return from 0.5 m beyond the wall (through a gap, say) lands in never-observed cells.
  const auto map = room_map();
  LaserScan s = wall_scan();
  for (std::size_t i = 40; i < 50; ++i) s.ranges[i] = static_cast<float>(double{s.ranges[i]} + 0.5);
  EXPECT_FALSE(MotionDetector({}).detect(map, s, {0.0, 0.0, 0.0}).has_value());
}

TEST(MotionDetector, RejectsBadOptions) {
  MotionDetectorOptions o;
  o.free_probability = 0.5;
  EXPECT_THROW(MotionDetector{o}, std::invalid_argument);
  o = {};
  o.min_points = 0;
  EXPECT_THROW(MotionDetector{o}, std::invalid_argument);
  o = {};
  o.margin = std::nan("");
  EXPECT_THROW(MotionDetector{o}, std::invalid_argument);
  o = {};
  o.range_cutoff = 0.0;
  EXPECT_THROW(MotionDetector{o}, std::invalid_argument);
}

}  // namespace
}  // namespace sensornet::sensor_node

// ScanFit on a hand-made robot map: a 4 m x 4 m room (free inside, one-cell walls on its
// faces x, y = +-2 m, unknown outside) and scans of it cast exactly from known poses.

#include "sensornet/fusion/scan_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sensornet::fusion {
namespace {

constexpr double kRes = 0.05;
constexpr double kHalf = 2.0;  // m: the room's inner faces
constexpr int kCells = 120;    // 6 m: the room and 1 m of unknown around it
constexpr double kDeg = M_PI / 180.0;

// Cell (x, y) of a kCells x kCells map whose lower-left corner is at (-3, -3): free if its
// centre is inside the room, a wall if it lies in the ring just outside, else unknown.
int8_t room_cell(int x, int y) {
  const double cx = -3.0 + (x + 0.5) * kRes, cy = -3.0 + (y + 0.5) * kRes;
  const double m = std::max(std::abs(cx), std::abs(cy));
  if (m < kHalf) return OccupancyGrid::kFree;
  if (m < kHalf + kRes) return OccupancyGrid::kOccupied;
  return OccupancyGrid::kUnknown;
}

OccupancyGrid room_map() {
  OccupancyGrid g;
  g.map_id = "robot";
  g.resolution = kRes;
  g.width = g.height = kCells;
  g.origin = {-3.0, -3.0, 0.0};
  g.data.resize(std::size_t{kCells} * kCells);
  for (int y = 0; y < kCells; ++y)
    for (int x = 0; x < kCells; ++x)
      g.data[std::size_t(y) * kCells + std::size_t(x)] = room_cell(x, y);
  return g;
}

LaserScan blank_scan(std::size_t beams) {
  LaserScan s;
  s.sensor_id = "s1";
  s.angle_min = static_cast<float>(-M_PI);
  s.angle_increment = static_cast<float>(2.0 * M_PI / static_cast<double>(beams));
  s.range_min = 0.02F;
  s.range_max = 5.6F;
  s.ranges.assign(beams, std::numeric_limits<float>::infinity());
  return s;
}

double beam_angle(const LaserScan& s, std::size_t i) {
  return double{s.angle_min} + static_cast<double>(i) * double{s.angle_increment};
}

// Exact ranges to the room's faces from `pose` (1 mm into the wall, off the cell boundary).
LaserScan room_scan(const Pose2D& pose, std::size_t beams = 360) {
  LaserScan s = blank_scan(beams);
  for (std::size_t i = 0; i < beams; ++i) {
    const double a = pose.theta + beam_angle(s, i);
    const double c = std::cos(a), sn = std::sin(a);
    double r = 1e9;
    if (c > 1e-12) r = std::min(r, (kHalf - pose.x) / c);
    if (c < -1e-12) r = std::min(r, (-kHalf - pose.x) / c);
    if (sn > 1e-12) r = std::min(r, (kHalf - pose.y) / sn);
    if (sn < -1e-12) r = std::min(r, (-kHalf - pose.y) / sn);
    s.ranges[i] = static_cast<float>(r + 0.001);
  }
  return s;
}

const Pose2D kTruth{0.3, -0.2, 0.4};

TEST(ScanFit, ScanFromTheTruePoseFitsCompletely) {
  const ScanFit fit(room_map());
  const Fit f = fit.fit(room_scan(kTruth), kTruth);
  EXPECT_EQ(f.judged, 360U);
  EXPECT_EQ(f.fitting, 360U);
  EXPECT_DOUBLE_EQ(f.fraction(), 1.0);
}

TEST(ScanFit, HandCountedReturns) {
  // From the room's centre facing +x; beam i at -180 + 60 i deg: 6 beams.
  const ScanFit fit(room_map());
  LaserScan s = blank_scan(6);
  s.ranges[0] = 2.01F;  // -180 deg: on the wall x = -2       -> judged, fits
  s.ranges[1] = 1.0F;   // -120 deg: in the free room         -> judged, does not fit
  s.ranges[2] = 0.01F;  //  -60 deg: below range_min          -> ignored
  // 0 deg: +inf (no return)                                   -> ignored
  s.ranges[4] = 2.9F;  //  60 deg: (1.45, 2.51), unknown beyond the wall -> ignored
  s.ranges[5] = 1.5F;  // 120 deg: (-0.75, 1.30), free                  -> judged, no fit
  const Fit f = fit.fit(s, {0.0, 0.0, 0.0});
  EXPECT_EQ(f.judged, 3U);
  EXPECT_EQ(f.fitting, 1U);
  EXPECT_NEAR(f.fraction(), 1.0 / 3.0, 1e-12);
  // Returns beyond range_cutoff are not judged.
  ScanFitOptions o;
  o.range_cutoff = 1.2;
  const Fit g = ScanFit(room_map(), o).fit(s, {0.0, 0.0, 0.0});
  EXPECT_EQ(g.judged, 1U);  // only the 1.0 m return
  EXPECT_EQ(g.fitting, 0U);
}

TEST(ScanFit, NoJudgedReturnsGiveFractionZero) {
  const ScanFit fit(room_map());
  const Fit f = fit.fit(blank_scan(10), {0.0, 0.0, 0.0});  // all +inf
  EXPECT_EQ(f.judged, 0U);
  EXPECT_EQ(f.fraction(), 0.0);
}

TEST(ScanFit, ThePosesThatFitCompletelyLieWithinTheWallDistanceOfTheTruth) {
  // Scan from the truth, judged at poses shifted along x (and, separately, y): the fit is
  // complete only while the shift keeps every return within wall_distance (0.15 m, 3 cells)
  // of a wall cell; beyond 0.15 + one cell (0.20 m) it never is.
  const ScanFit fit(room_map());
  const LaserScan s = room_scan(kTruth);
  for (int k = -30; k <= 30; ++k) {
    const double d = 0.01 * k;
    for (const Pose2D& p : {Pose2D{kTruth.x + d, kTruth.y, kTruth.theta},
                            Pose2D{kTruth.x, kTruth.y + d, kTruth.theta}}) {
      const double fr = fit.fit(s, p).fraction();
      if (std::abs(d) <= 0.1 + 1e-9) {
        EXPECT_EQ(fr, 1.0) << "shift " << d;
      }
      if (std::abs(d) >= 0.2 - 1e-9) {
        EXPECT_LT(fr, 0.8) << "shift " << d;
      }
    }
  }
  // A heading 1 deg off moves no return (ranges <= 2.9 m) more than 51 mm: still complete.
  // 10 deg moves the returns on the walls met head-on 0.3 - 0.5 m off them.
  EXPECT_EQ(fit.fit(s, {kTruth.x, kTruth.y, kTruth.theta + 1 * kDeg}).fraction(), 1.0);
  const double f5 = fit.fit(s, {kTruth.x, kTruth.y, kTruth.theta + 5 * kDeg}).fraction();
  const double f10 = fit.fit(s, {kTruth.x, kTruth.y, kTruth.theta + 10 * kDeg}).fraction();
  EXPECT_LT(f5, 1.0);
  EXPECT_LT(f10, f5);
  EXPECT_LT(f10, 0.8);
}

TEST(ScanFit, HonoursTheMapOriginYaw) {
  // The same room described by a grid whose origin is rotated 90 deg (its +x axis along
  // the world's +y, lower-left corner at (3, -3)): the room is symmetric, so the cell data
  // are the same. GridGeometry honours origin.theta (map_server YAML may carry a yaw);
  // ScanFit must either do the same or refuse the map, never judge in the wrong place.
  OccupancyGrid g = room_map();
  g.origin = {3.0, -3.0, M_PI / 2};
  try {
    const ScanFit fit(g);
    const Fit f = fit.fit(room_scan(kTruth), kTruth);
    EXPECT_EQ(f.judged, 360U);
    EXPECT_EQ(f.fitting, 360U);
  } catch (const std::invalid_argument&) {
    SUCCEED() << "refused a map with a yawed origin";
  }
}

TEST(ScanFit, RejectsBadOptionsAndMaps) {
  ScanFitOptions o;
  o.wall_distance = 0.0;
  EXPECT_THROW(ScanFit(room_map(), o), std::invalid_argument);
  o = {};
  o.range_cutoff = std::nan("");
  EXPECT_THROW(ScanFit(room_map(), o), std::invalid_argument);
  o = {};
  o.occupied_threshold = 101;
  EXPECT_THROW(ScanFit(room_map(), o), std::invalid_argument);
  OccupancyGrid g = room_map();
  g.data.pop_back();
  EXPECT_THROW(ScanFit{g}, std::invalid_argument);
  g = room_map();
  g.resolution = 0.0;
  EXPECT_THROW(ScanFit{g}, std::invalid_argument);
}

}  // namespace
}  // namespace sensornet::fusion

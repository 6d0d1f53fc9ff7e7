// ScanMedian: the per-beam median over a window of scans, with hand-picked ranges whose
// medians are known, outliers and missing returns included.

#include "sensornet/fusion/scan_median.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace sensornet::fusion {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Three beams at -90, 0, +90 deg, stamped t.
LaserScan scan3(double t, float a, float b, float c) {
  LaserScan s;
  s.header.stamp = Time::from_seconds(t);
  s.sensor_id = "s1";
  s.angle_min = static_cast<float>(-M_PI / 2);
  s.angle_increment = static_cast<float>(M_PI / 2);
  s.range_min = 0.02F;
  s.range_max = 5.6F;
  s.ranges = {a, b, c};
  return s;
}

ScanMedianOptions window5() {
  ScanMedianOptions o;
  o.window = 5;
  o.min_interval = 0.5;
  return o;
}

TEST(ScanMedian, EmptyUntilAScanArrives) {
  ScanMedian m(window5());
  EXPECT_EQ(m.scans(), 0U);
  EXPECT_TRUE(m.points().empty());
}

TEST(ScanMedian, MedianPerBeamIgnoresOutliersAndMissingReturns) {
  ScanMedian m(window5());
  // Beam -90 deg: 1.00 1.10 5.00 (a person's shadow... an outlier) 0.90 1.05 -> 1.05.
  // Beam 0 deg: 2.0, inf, 2.2, NaN, 0.01 (below range_min): 2 valid of 5 < 50 % -> dropped.
  // Beam +90 deg: 3.0 3.1 0.4 (someone crossing) 2.9 inf -> 4 valid, upper median 3.0.
  const std::vector<std::array<float, 3>> rows = {{1.00F, 2.0F, 3.0F},
                                                  {1.10F, kInf, 3.1F},
                                                  {5.00F, 2.2F, 0.4F},
                                                  {0.90F, kNaN, 2.9F},
                                                  {1.05F, 0.01F, kInf}};
  for (std::size_t k = 0; k < rows.size(); ++k)
    m.add(scan3(10.0 + static_cast<double>(k), rows[k][0], rows[k][1], rows[k][2]));
  EXPECT_EQ(m.scans(), 5U);
  const std::vector<Point2D> p = m.points();
  ASSERT_EQ(p.size(), 2U);
  EXPECT_NEAR(p[0].x, 0.0, 1e-6);
  EXPECT_NEAR(p[0].y, -1.05, 1e-6);
  // Of 2.9 3.0 3.1 0.4 sorted (0.4 2.9 3.0 3.1) the element at index 2: 3.0 — the outlier
  // 0.4 does not pull it.
  EXPECT_NEAR(p[1].x, 0.0, 1e-6);
  EXPECT_NEAR(p[1].y, 3.0, 1e-6);
}

TEST(ScanMedian, ScansCloserThanMinIntervalAreSkipped) {
  ScanMedian m(window5());
  m.add(scan3(1.0, 1.0F, 1.0F, 1.0F));
  m.add(scan3(1.2, 4.0F, 4.0F, 4.0F));  // 0.2 s later: skipped
  m.add(scan3(1.4, 4.0F, 4.0F, 4.0F));  // 0.4 s after the kept one: skipped
  EXPECT_EQ(m.scans(), 1U);
  m.add(scan3(1.5, 2.0F, 2.0F, 2.0F));  // 0.5 s: kept
  m.add(scan3(2.0, 3.0F, 3.0F, 3.0F));  // kept
  EXPECT_EQ(m.scans(), 3U);
  const auto p = m.points();
  ASSERT_EQ(p.size(), 3U);
  EXPECT_NEAR(p[1].x, 2.0, 1e-6);  // median of 1, 2, 3 (the 4 m scans never counted)
}

TEST(ScanMedian, OnlyTheLastWindowScansCount) {
  ScanMedian m(window5());
  for (int k = 0; k < 5; ++k) m.add(scan3(k, 1.0F, 1.0F, 1.0F));
  for (int k = 5; k < 8; ++k) m.add(scan3(k, 4.0F, 4.0F, 4.0F));
  // Window: 1 1 4 4 4 -> 4.
  EXPECT_EQ(m.scans(), 5U);
  ASSERT_EQ(m.points().size(), 3U);
  EXPECT_NEAR(m.points()[1].x, 4.0, 1e-6);
}

TEST(ScanMedian, AnotherBeamLayoutStartsOver) {
  ScanMedian m(window5());
  for (int k = 0; k < 4; ++k) m.add(scan3(k, 1.0F, 1.0F, 1.0F));
  LaserScan other = scan3(4.0, 2.0F, 2.0F, 2.0F);
  other.angle_min = 0.0F;  // beams at 0, 90, 180 deg
  m.add(other);
  EXPECT_EQ(m.scans(), 1U);
  const auto p = m.points();
  ASSERT_EQ(p.size(), 3U);
  EXPECT_NEAR(p[0].x, 2.0, 1e-6);
  EXPECT_NEAR(p[0].y, 0.0, 1e-6);
  EXPECT_NEAR(p[2].x, -2.0, 1e-6);
  // A scan with more beams starts over too.
  LaserScan four = other;
  four.header.stamp = Time::from_seconds(5.0);
  four.ranges.push_back(2.0F);
  m.add(four);
  EXPECT_EQ(m.scans(), 1U);
  EXPECT_EQ(m.points().size(), 4U);
  m.reset();
  EXPECT_EQ(m.scans(), 0U);
  EXPECT_TRUE(m.points().empty());
}

TEST(ScanMedian, MediansBeyondTheCutoffAreDropped) {
  ScanMedianOptions o = window5();
  o.range_cutoff = 3.0;
  ScanMedian m(o);
  for (int k = 0; k < 3; ++k) m.add(scan3(k, 2.9F, 3.1F, 2.0F + static_cast<float>(k)));
  // Medians: 2.9 (kept), 3.1 (beyond), 3.0 (the cutoff itself is kept).
  const auto p = m.points();
  ASSERT_EQ(p.size(), 2U);
  EXPECT_NEAR(p[0].y, -2.9, 1e-6);
  EXPECT_NEAR(p[1].y, 3.0, 1e-6);
}

TEST(ScanMedian, RejectsBadOptions) {
  ScanMedianOptions o;
  o.window = 0;
  EXPECT_THROW(ScanMedian{o}, std::invalid_argument);
  o = {};
  o.min_interval = -1.0;
  EXPECT_THROW(ScanMedian{o}, std::invalid_argument);
  o = {};
  o.min_valid = 0.0;
  EXPECT_THROW(ScanMedian{o}, std::invalid_argument);
  o = {};
  o.range_cutoff = std::nan("");
  EXPECT_THROW(ScanMedian{o}, std::invalid_argument);
}

TEST(ScanMedian, AsOfATimeTakesTheNewestWindowStampedNoLater) {
  ScanMedian m(window5());  // keeps 10 rows, takes the median of 5
  for (int k = 0; k < 8; ++k) {
    const auto r = 0.5F * static_cast<float>(k + 1);
    m.add(scan3(10.0 + k, r, r, r));  // 0.5, 1.0 .. 4.0 m at 10..17 s
  }
  // All: 2.0 .. 4.0 -> 3.0. As of 13.5 s: 0.5 .. 2.0 -> upper median 1.5. As of 15 s:
  // 1.0 .. 3.0 -> 2.0. Before the first: nothing.
  EXPECT_EQ(m.scans(), 5U);
  EXPECT_NEAR(m.points()[1].x, 3.0, 1e-6);
  EXPECT_EQ(m.scans(13.5), 4U);
  EXPECT_NEAR(m.points(13.5)[1].x, 1.5, 1e-6);
  EXPECT_EQ(m.scans(15.0), 5U);
  EXPECT_NEAR(m.points(15.0)[1].x, 2.0, 1e-6);
  EXPECT_EQ(m.scans(9.0), 0U);
  EXPECT_TRUE(m.points(9.0).empty());
  // Past the rows kept (10, now 14 .. 23 s): the oldest are gone.
  for (int k = 8; k < 14; ++k) m.add(scan3(10.0 + k, 4.5F, 4.5F, 4.5F));
  EXPECT_EQ(m.scans(13.5), 0U);
  EXPECT_EQ(m.scans(15.0), 2U);  // 14 and 15 s
}

}  // namespace
}  // namespace sensornet::fusion

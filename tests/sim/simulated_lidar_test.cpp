#include "sensornet/sim/simulated_lidar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "sim_fixtures.hpp"

namespace sensornet::sim {
namespace {

using simtest::room;

// A device whose beams all look (almost) straight ahead, with a preset's noise model.
DeviceModel narrow(DeviceModel m) {
  m.beams = 1000;
  m.angle_min = -1e-5F;
  m.angle_increment = 2e-8F;
  return m;
}

struct NoiseCase {
  const char* name;
  DeviceModel model;
  double distance;  // from the sensor to the wall column at x = 3.0
};

void check_noise(const NoiseCase& c) {
  auto world = room();
  const Pose2D pose{3.0 - c.distance, 0.0, 0.0};
  const double truth = world->cast(pose.x, pose.y, 0.0, 100.0);
  ASSERT_NEAR(truth, c.distance, 1e-9);
  SimulatedLidar lidar(world, narrow(c.model), 42);
  const double sigma = c.model.sigma_at(truth);
  double sum = 0.0;
  double sum2 = 0.0;
  std::size_t n = 0;
  for (int k = 0; k < 20; ++k) {
    const LaserScan s = lidar.scan_at(pose, Time{k, 0});
    for (const float r : s.ranges) {
      ASSERT_TRUE(std::isfinite(r));
      const double e = double{r} - truth;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / static_cast<double>(n);
  const double sd = std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
  EXPECT_LT(std::abs(mean), 0.05 * sigma) << c.name;  // 20000 samples: SE 0.007 sigma
  EXPECT_NEAR(sd, sigma, 0.10 * sigma) << c.name;
}

TEST(SimLidarNoise, MeanAndSigmaMatchTheModel) {
  check_noise({"URG near", DeviceModel::urg_04lx_ug01(), 0.6});  // sigma 10 mm
  check_noise({"URG far", DeviceModel::urg_04lx_ug01(), 4.0});   // sigma 40 mm
  check_noise({"UTM near", DeviceModel::utm_30lx(), 5.0});       // sigma 10 mm
}

TEST(SimLidarNoise, UtmFarSigma) {
  // 12 m needs a bigger room: a 0.1 m grid 30 m wide with a wall at x = 12.
  OccupancyGrid g;
  g.resolution = 0.1;
  g.width = 300;
  g.height = 10;
  g.origin = {0.0, -0.5, 0.0};
  g.data.assign(3000, 0);
  for (uint32_t iy = 0; iy < 10; ++iy) g.data[iy * 300 + 120] = 100;
  auto world = std::make_shared<World>(g);
  SimulatedLidar lidar(world, narrow(DeviceModel::utm_30lx()), 7);
  double sum = 0.0;
  double sum2 = 0.0;
  std::size_t n = 0;
  const double truth = world->cast(0.0, 0.0, 0.0, 100.0);
  ASSERT_NEAR(truth, 12.0, 1e-9);
  for (int k = 0; k < 20; ++k) {
    for (const float r : lidar.scan_at({0.0, 0.0, 0.0}, Time{k, 0}).ranges) {
      sum += double{r} - truth;
      sum2 += (double{r} - truth) * (double{r} - truth);
      ++n;
    }
  }
  const double mean = sum / static_cast<double>(n);
  const double sd = std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
  EXPECT_LT(std::abs(mean), 0.05 * 0.03);
  EXPECT_NEAR(sd, 0.03, 0.003);
}

TEST(SimLidar, ScanLayoutAndNoReturn) {
  auto world = room();
  SimulatedLidarOptions options;
  options.sensor_id = "s1";
  options.noise = false;
  SimulatedLidar lidar(world, DeviceModel::urg_04lx_ug01(), 1, options);
  // At (2.0, 0): the wall ahead at 1.0 m; the room is 8 m wide, beyond 5.6 m behind.
  const LaserScan s = lidar.scan_at({2.0, 0.0, 0.0}, Time{5, 0});
  EXPECT_EQ(s.sensor_id, "s1");
  EXPECT_EQ(s.header.stamp, (Time{5, 0}));
  ASSERT_EQ(s.ranges.size(), 683U);
  EXPECT_FLOAT_EQ(s.angle_min, DeviceModel::urg_04lx_ug01().angle_min);
  EXPECT_FLOAT_EQ(s.range_max, 5.6F);
  EXPECT_FLOAT_EQ(s.ranges[341], 1.0F);  // straight ahead, exact without noise
  // From (0, 0) facing -x: the border cell ix = 0 ends at x = -3.95.
  const LaserScan back = lidar.scan_at({0.0, 0.0, std::numbers::pi}, Time{5, 0});
  EXPECT_NEAR(back.ranges[341], 3.95F, 1e-6F);  // border cell ix = 0 ends at x = -3.95
  // Out of range: from (-3, 0) facing +x the wall is 6 m away > 5.6 m.
  const LaserScan far = lidar.scan_at({-3.0, 0.0, 0.0}, Time{5, 0});
  EXPECT_EQ(far.ranges[341], std::numeric_limits<float>::infinity());
  // Too close: 1 cm from the wall (range_min 2 cm) gives -infinity.
  const LaserScan close = lidar.scan_at({2.99, 0.0, 0.0}, Time{5, 0});
  EXPECT_EQ(close.ranges[341], -std::numeric_limits<float>::infinity());
}

TEST(SimLidar, Deterministic) {
  auto world = room();
  SimulatedLidar a(world, DeviceModel::urg_04lx_ug01(), 1234);
  SimulatedLidar b(world, DeviceModel::urg_04lx_ug01(), 1234);
  SimulatedLidar c(world, DeviceModel::urg_04lx_ug01(), 1235);
  const Pose2D pose{0.3, -0.2, 0.4};
  for (int k = 0; k < 3; ++k) {
    const LaserScan sa = a.scan_at(pose, Time{k, 0});
    const LaserScan sb = b.scan_at(pose, Time{k, 0});
    const LaserScan sc = c.scan_at(pose, Time{k, 0});
    EXPECT_EQ(sa, sb);  // bit-identical (operator== on every float)
    EXPECT_NE(sa.ranges, sc.ranges);
  }
  // Successive scans of one lidar differ (fresh noise).
  EXPECT_NE(a.scan_at(pose, Time{9, 0}).ranges, a.scan_at(pose, Time{9, 0}).ranges);
  a.reseed(77);
  b.reseed(77);
  EXPECT_EQ(a.scan_at(pose, {}), b.scan_at(pose, {}));
}

TEST(SimLidar, WalkerCrossesTheBeamAtTheRightTime) {
  auto world = room();
  // A person walking up the line x = 1.5 at 1 m/s, from y = -2 (t = 0) to y = 2 (t = 4).
  Walker person;
  person.path = {{1.5, -2.0}, {1.5, 2.0}};
  person.speed = 1.0;
  person.radius = 0.2;
  world->add_walker(person);
  SimulatedLidarOptions options;
  options.noise = false;
  SimulatedLidar lidar(world, DeviceModel::urg_04lx_ug01(), 1, options);
  const Pose2D pose{0.0, 0.0, 0.0};  // beam 341 runs along y = 0 to the wall at x = 3
  const auto front = [&](double t) {
    return lidar.scan_at(pose, Time::from_seconds(t)).ranges[341];
  };
  // The circle first touches y = 0 when its centre is at y = -0.2: t = 1.8 s.
  EXPECT_FLOAT_EQ(front(0.0), 3.0F);
  EXPECT_FLOAT_EQ(front(1.7), 3.0F);
  EXPECT_FLOAT_EQ(front(1.79), 3.0F);
  EXPECT_LT(front(1.81), 1.5F);
  EXPECT_FLOAT_EQ(front(2.0), 1.3F);  // centred on the beam: 1.5 - 0.2
  EXPECT_LT(front(2.19), 1.5F);
  EXPECT_FLOAT_EQ(front(2.21), 3.0F);  // gone past
  // Beams well to the side never see it at t = 2 (it is 0.4 m wide at 1.3..1.7 m).
  const LaserScan s = lidar.scan_at(pose, Time::from_seconds(2.0));
  EXPECT_FLOAT_EQ(s.ranges[341 + 60], lidar.scan_at(pose, Time{0, 0}).ranges[341 + 60]);
  // It comes back (back and forth) at t = 4 + 2.2 - 2 ... centre at y = 0 again at t = 6.
  EXPECT_FLOAT_EQ(front(6.0), 1.3F);
}

TEST(SimLidar, WallsCastOnceForAPoseGiveTheScansOfAFreshCast) {
  // A lidar that keeps its walls across scans, moved between poses and back, with a walker
  // crossing: every scan equals that of a lidar casting everything anew.
  auto world = room();
  Walker person;
  person.path = {{1.5, -2.0}, {1.5, 2.0}};
  person.radius = 0.2;
  world->add_walker(person);
  SimulatedLidarOptions options;
  options.noise = false;
  SimulatedLidar kept(world, DeviceModel::urg_04lx_ug01(), 1, options);
  const Pose2D a{0.0, 0.0, 0.0};
  const Pose2D b{-1.0, 0.5, 1.2};
  const Pose2D poses[] = {a, a, b, a, b, b, a};
  for (std::size_t k = 0; k < std::size(poses); ++k) {
    const Time t = Time::from_seconds(1.5 + 0.2 * static_cast<double>(k));
    SimulatedLidar fresh(world, DeviceModel::urg_04lx_ug01(), 1, options);
    EXPECT_EQ(kept.scan_at(poses[k], t), fresh.scan_at(poses[k], t)) << "scan " << k;
  }
  // The walker shows in the kept lidar's scans (walls alone would be 3.0 m ahead).
  EXPECT_FLOAT_EQ(kept.scan_at(a, Time::from_seconds(2.0)).ranges[341], 1.3F);
}

}  // namespace
}  // namespace sensornet::sim

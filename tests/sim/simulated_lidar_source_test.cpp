#include "sensornet/sim/simulated_lidar_source.hpp"

#include <gtest/gtest.h>

#include "sim_fixtures.hpp"

namespace sensornet::sim {
namespace {

using namespace std::chrono_literals;
using simtest::room;

TEST(SimSource, NonRealtimeStampsAdvanceByExactlyScanTime) {
  SimulatedLidarSourceOptions options;
  options.sensor_pose = {0.5, 0.5, 0.0};
  options.start_time = Time{1000, 500'000'000};
  options.max_scans = 50;
  options.lidar.sensor_id = "simA";
  SimulatedLidarSource source(room(), DeviceModel::urg_04lx_ug01(), options);
  EXPECT_EQ(source.period_ns(), 100'000'000);
  const lidar::LidarInfo info = source.info();
  EXPECT_EQ(info.model, "URG-04LX-UG01");
  EXPECT_EQ(info.beams, 683U);
  EXPECT_FLOAT_EQ(info.scan_time, 0.1F);

  const auto t0 = std::chrono::steady_clock::now();
  int64_t expected = options.start_time->nanoseconds();
  int n = 0;
  while (auto scan = source.next(1000ms)) {
    EXPECT_EQ(scan->header.stamp.nanoseconds(), expected);
    EXPECT_EQ(scan->sensor_id, "simA");
    EXPECT_EQ(scan->ranges.size(), 683U);
    expected += 100'000'000;
    ++n;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);  // did not wait 5 s
  EXPECT_EQ(n, 50);
  EXPECT_TRUE(source.finished());
  EXPECT_FALSE(source.next(0ms));
  EXPECT_EQ(source.stats().scans, 50U);
  EXPECT_EQ(source.stats().timeouts, 0U);
}

TEST(SimSource, UtmPeriodAndEndless) {
  SimulatedLidarSourceOptions options;
  options.start_time = Time{};
  SimulatedLidarSource source(room(), DeviceModel::utm_30lx(), options);
  EXPECT_EQ(source.period_ns(), 25'000'000);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(source.next(0ms));
  EXPECT_FALSE(source.finished());
  EXPECT_EQ(source.next_stamp().nanoseconds(), int64_t{100} * 25'000'000);
}

TEST(SimSource, ScanIntervalSkipsRevolutions) {
  // SCIP's scan interval 9 on a URG-04LX (0.1 s a revolution): one scan a second.
  SimulatedLidarSourceOptions options;
  options.start_time = Time{7, 0};
  options.scan_interval = 9;
  SimulatedLidarSource source(room(), DeviceModel::urg_04lx_ug01(), options);
  EXPECT_EQ(source.period_ns(), 1'000'000'000);
  for (int k = 0; k < 3; ++k) {
    const auto scan = source.next(0ms);
    ASSERT_TRUE(scan);
    EXPECT_EQ(scan->header.stamp, (Time{7 + k, 0}));
    EXPECT_FLOAT_EQ(scan->scan_time, 0.1F);  // a revolution still takes 0.1 s
  }
  options.scan_interval = 10;
  EXPECT_THROW(SimulatedLidarSource(room(), DeviceModel::urg_04lx_ug01(), options),
               std::invalid_argument);
}

TEST(SimSource, SameSeedSameScans) {
  SimulatedLidarSourceOptions options;
  options.start_time = Time{};
  options.seed = 99;
  SimulatedLidarSource a(room(), DeviceModel::urg_04lx_ug01(), options);
  SimulatedLidarSource b(room(), DeviceModel::urg_04lx_ug01(), options);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(a.next(0ms), b.next(0ms));
}

TEST(SimSource, RealtimePacesToTheWallClock) {
  SimulatedLidarSourceOptions options;
  options.start_time = Time{};
  options.realtime = true;
  options.max_scans = 3;
  SimulatedLidarSource source(room(), DeviceModel::urg_04lx_ug01(), options);  // 100 ms
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(source.next(100ms));  // the first is due at once
  EXPECT_FALSE(source.next(0ms));   // the second is 100 ms away
  EXPECT_EQ(source.stats().timeouts, 1U);
  int n = 1;
  while (auto scan = source.next(500ms)) {
    EXPECT_EQ(scan->header.stamp.nanoseconds(), n * 100'000'000);
    EXPECT_GE(std::chrono::steady_clock::now() - t0, n * 100ms);
    ++n;
  }
  EXPECT_EQ(n, 3);
  EXPECT_TRUE(source.finished());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
}

TEST(SimSource, MovedSensorSeesTheNewPose) {
  SimulatedLidarSourceOptions options;
  options.start_time = Time{};
  options.lidar.noise = false;
  options.sensor_pose = {2.0, 0.0, 0.0};
  SimulatedLidarSource source(room(), DeviceModel::urg_04lx_ug01(), options);
  EXPECT_FLOAT_EQ(source.next(0ms)->ranges[341], 1.0F);
  source.set_pose({2.5, 0.0, 0.0});
  EXPECT_FLOAT_EQ(source.next(0ms)->ranges[341], 0.5F);
}

}  // namespace
}  // namespace sensornet::sim

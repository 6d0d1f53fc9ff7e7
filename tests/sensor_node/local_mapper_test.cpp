// The sensor pipeline (LocalMapper) in a simulated Intel lab: map quality against
// ground truth, and motion detection with and without a person walking by.

#include "sensornet/sensor_node/local_mapper.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "map_agreement.hpp"
#include "sensornet/sim/simulated_lidar.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::sensor_node {
namespace {

const char* kIntel = SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz";

struct IntelWorld {
  IntelWorld() : grid(worlds::map_carmen_log(kIntel)) {}
  OccupancyGrid grid;
};

const IntelWorld& intel() {
  static const IntelWorld w;
  return w;
}

LocalMapperOptions options() {
  LocalMapperOptions o;
  o.sensor_id = "s0";
  return o;
}

// A sensor in the corridor where the Intel log starts (about 2 m wide, along x),
// looking down it.
const Pose2D kPose{0.6, 0.0, 0.0};

TEST(LocalMapper, MapAgreesWithGroundTruthOnAtLeast95PercentOfObservedCells) {
  auto world = std::make_shared<sim::World>(intel().grid);
  sim::SimulatedLidar lidar(world, sim::DeviceModel::urg_04lx_ug01(), 7, {.sensor_id = "s0"});
  LocalMapper mapper(options());
  for (int i = 0; i < 50; ++i)
    mapper.process(lidar.scan_at(kPose, Time::from_seconds(100 + 0.1 * i)));
  const OccupancyGrid map = mapper.map_message(Time{});
  const testing::Agreement a = testing::map_agreement(map, kPose, intel().grid);
  std::printf("agreement %.4f over %zu cells, occupied %.4f over %zu\n", a.fraction(), a.compared,
              a.occupied_fraction(), a.occupied_compared);
  EXPECT_GT(a.compared, 2000U) << "the sensor should see a good part of its 5 m disc";
  EXPECT_GT(a.occupied_compared, 100U);
  EXPECT_GE(a.fraction(), 0.95) << a.agreeing << " of " << a.compared;
  EXPECT_GE(a.occupied_fraction(), 0.9) << a.occupied_agreeing << " of " << a.occupied_compared;
  // The same map placed wrongly (rotated by 90 degrees) fails the metric.
  const testing::Agreement wrong =
      testing::map_agreement(map, {kPose.x, kPose.y, kPose.theta + M_PI / 2}, intel().grid);
  EXPECT_LT(wrong.occupied_fraction(), 0.5);
}

TEST(LocalMapper, StaticSceneRaisesNoMotion) {
  auto world = std::make_shared<sim::World>(intel().grid);
  sim::SimulatedLidar lidar(world, sim::DeviceModel::urg_04lx_ug01(), 3, {.sensor_id = "s0"});
  LocalMapper mapper(options());
  int events = 0;
  for (int i = 0; i < 300; ++i) {
    events +=
        mapper.process(lidar.scan_at(kPose, Time::from_seconds(100 + 0.1 * i))).motion.has_value();
  }
  EXPECT_EQ(events, 0);
  EXPECT_EQ(mapper.motion_events(), 0U);
}

TEST(LocalMapper, WalkerCrossingTheViewRaisesMotionWhereTheWalkerIs) {
  auto world = std::make_shared<sim::World>(intel().grid);
  // A person crossing the corridor 2.5 m in front of the sensor, from 0.6 m on its
  // right to 0.6 m on its left, from t = 105 s.
  const double c = std::cos(kPose.theta);
  const double s = std::sin(kPose.theta);
  sim::Walker w;
  const Point2D a{kPose.x + 2.5 * c + 0.6 * s, kPose.y + 2.5 * s - 0.6 * c};
  const Point2D b{kPose.x + 2.5 * c - 0.6 * s, kPose.y + 2.5 * s + 0.6 * c};
  w.path = {a, b};
  w.speed = 0.3;
  w.start_time = 105.0;
  ASSERT_FALSE(world->occupied(a.x, a.y));
  ASSERT_FALSE(world->occupied(b.x, b.y));
  world->add_walker(w);
  sim::SimulatedLidar lidar(world, sim::DeviceModel::urg_04lx_ug01(), 5, {.sensor_id = "s0"});
  // Learn the scene without the walker first (a copy of the world without it).
  auto empty = std::make_shared<sim::World>(intel().grid);
  sim::SimulatedLidar learn(empty, sim::DeviceModel::urg_04lx_ug01(), 5, {.sensor_id = "s0"});
  LocalMapper mapper(options());
  for (int i = 0; i < 50; ++i)
    mapper.process(learn.scan_at(kPose, Time::from_seconds(100 + 0.1 * i)));
  int events = 0;
  for (int i = 0; i < 40; ++i) {
    const double t = 105.0 + 0.1 * i;
    const auto r = mapper.process(lidar.scan_at(kPose, Time::from_seconds(t)));
    if (!r.motion) continue;
    ++events;
    // The event is in the sensor frame: where the walker is, seen from the sensor.
    const Point2D p = w.position_at(t);
    const double dx = p.x - kPose.x;
    const double dy = p.y - kPose.y;
    const Point2D expected{c * dx + s * dy, -s * dx + c * dy};
    EXPECT_NEAR(r.motion->centroid.x, expected.x, 0.3) << "t=" << t;
    EXPECT_NEAR(r.motion->centroid.y, expected.y, 0.3) << "t=" << t;
    EXPECT_GE(r.motion->point_count, 3U);
  }
  EXPECT_GE(events, 36) << "the walker is in plain view for all 40 scans";
}

}  // namespace
}  // namespace sensornet::sensor_node

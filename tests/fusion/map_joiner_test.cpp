// Map joining by hand: log-odds sums, unknown cells, rotated sensor maps resampled onto
// the robot map's lattice, bounds grown to hold every sensor map.

#include "sensornet/fusion/map_joiner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sensornet::fusion {
namespace {

OccupancyGrid grid(uint32_t w, uint32_t h, double res, Pose2D origin, int8_t fill) {
  OccupancyGrid g;
  g.resolution = res;
  g.width = w;
  g.height = h;
  g.origin = origin;
  g.data.assign(std::size_t{w} * h, fill);
  return g;
}

int8_t at(const OccupancyGrid& g, double x, double y) {
  const long cx = static_cast<long>(std::floor((x - g.origin.x) / g.resolution));
  const long cy = static_cast<long>(std::floor((y - g.origin.y) / g.resolution));
  return g.data[static_cast<std::size_t>(cy) * g.width + static_cast<std::size_t>(cx)];
}

TEST(MapJoiner, TheRobotMapAloneComesBackAsItWas) {
  OccupancyGrid robot = grid(20, 10, 0.1, {-1.0, -0.5, 0.0}, OccupancyGrid::kUnknown);
  robot.data[3] = 0;
  robot.data[25] = 100;
  robot.data[40] = 50;
  const OccupancyGrid g = join_maps(robot, {});
  EXPECT_EQ(g.width, 20U);
  EXPECT_EQ(g.height, 10U);
  EXPECT_DOUBLE_EQ(g.origin.x, -1.0);
  EXPECT_EQ(g.data[3], 12);   // clamped at 0.12
  EXPECT_EQ(g.data[25], 97);  // clamped at 0.97
  EXPECT_EQ(g.data[40], 50);
  EXPECT_EQ(g.data[0], OccupancyGrid::kUnknown);
}

TEST(MapJoiner, EvidenceAddsInLogOdds) {
  const OccupancyGrid robot = grid(10, 10, 0.1, {0, 0, 0}, 70);
  const OccupancyGrid sensor = grid(10, 10, 0.1, {0, 0, 0}, 70);
  const OccupancyGrid g = join_maps(robot, {{&sensor, {0, 0, 0}, 1.0}});
  // logit(0.7) * 2 -> p = 0.49 / (0.49 + 0.09) = 0.8448
  EXPECT_EQ(g.data[55], 84);
  const OccupancyGrid free_sensor = grid(10, 10, 0.1, {0, 0, 0}, 30);
  const OccupancyGrid h = join_maps(robot, {{&free_sensor, {0, 0, 0}, 1.0}});
  EXPECT_EQ(h.data[55], 50);  // equal and opposite evidence cancels
}

TEST(MapJoiner, ARotatedSensorMapLandsWhereItsPoseSaysAndGrowsTheBounds) {
  const OccupancyGrid robot = grid(40, 40, 0.1, {0, 0, 0}, OccupancyGrid::kUnknown);
  // Sensor map 2 m x 1 m in its own frame, origin at (-1, -0.5), one wall cell:
  // [0.8, 0.9) x [0, 0.1) in the sensor frame.
  OccupancyGrid sensor = grid(20, 10, 0.1, {-1.0, -0.5, 0.0}, 0);
  sensor.data[5 * 20 + 18] = 100;
  // Sensor at (3.5, 3.9) facing +y: its +x axis is the world's +y.
  const Pose2D pose{3.5, 3.9, M_PI / 2};
  const OccupancyGrid g = join_maps(robot, {{&sensor, pose, 1.0}});
  // The wall's centre: sensor (0.85, 0.05) -> world (3.5 - 0.05, 3.9 + 0.85), beyond the
  // robot map's 4 m: the bounds grew to hold the sensor map (up to y = 3.9 + 1.0).
  EXPECT_GE(g.origin.y + g.height * g.resolution, 4.9 - 1e-9);
  EXPECT_EQ(at(g, 3.45, 4.75), 97);
  EXPECT_EQ(at(g, 3.55, 4.75), 12);
  EXPECT_EQ(at(g, 3.5, 4.0), 12);  // free in front of the sensor
  EXPECT_EQ(at(g, 1.0, 1.0), OccupancyGrid::kUnknown);
  // The lattice is the robot map's: origin shifted by whole cells.
  EXPECT_NEAR(std::remainder(g.origin.x, 0.1), 0.0, 1e-9);
  EXPECT_NEAR(std::remainder(g.origin.y, 0.1), 0.0, 1e-9);
}

TEST(MapJoiner, BadInputIsNamed) {
  OccupancyGrid robot = grid(10, 10, 0.1, {0, 0, 0}, 0);
  robot.data.pop_back();
  EXPECT_THROW(join_maps(robot, {}), std::invalid_argument);
  const OccupancyGrid ok = grid(10, 10, 0.1, {0, 0, 0.3}, 0);
  try {
    join_maps(ok, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("axis-aligned"), std::string::npos);
  }
}

}  // namespace
}  // namespace sensornet::fusion

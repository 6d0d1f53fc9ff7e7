#pragma once
// How well a sensor's local map (in its own frame) agrees with the world's ground
// truth, given the sensor's true pose.
//
// Metric: every local cell the map calls free (value <= 19) or occupied (>= 65) is
// placed in the world by the sensor's pose and compared with the world cell under
// its centre (wall = value >= 65). Cells whose world neighbourhood (one cell each
// way) holds both wall and free are boundary cells and count as agreeing either
// way: half a cell of discretisation is not a mapping error. agreement =
// agreeing / compared; the same over occupied cells alone is reported too.

#include <cmath>
#include <cstddef>

#include "sensornet/messages/occupancy_grid.hpp"

namespace sensornet::testing {

struct Agreement {
  std::size_t compared = 0;
  std::size_t agreeing = 0;
  std::size_t occupied_compared = 0;  // cells the map calls occupied ...
  std::size_t occupied_agreeing = 0;  // ... that are walls (or wall boundaries) in the world
  double fraction() const {
    return compared == 0 ? 0.0 : static_cast<double>(agreeing) / static_cast<double>(compared);
  }
  // Free cells dominate a map: this one tells a misplaced map from a good one.
  double occupied_fraction() const {
    return occupied_compared == 0
               ? 0.0
               : static_cast<double>(occupied_agreeing) / static_cast<double>(occupied_compared);
  }
};

inline Agreement map_agreement(const OccupancyGrid& local, const Pose2D& sensor_pose,
                               const OccupancyGrid& world) {
  Agreement a;
  auto world_value = [&](long ix, long iy) -> int {
    if (ix < 0 || iy < 0 || ix >= static_cast<long>(world.width) ||
        iy >= static_cast<long>(world.height))
      return -1;
    return world.data[static_cast<std::size_t>(iy) * world.width + static_cast<std::size_t>(ix)];
  };
  const double c = std::cos(sensor_pose.theta);
  const double s = std::sin(sensor_pose.theta);
  for (uint32_t y = 0; y < local.height; ++y) {
    for (uint32_t x = 0; x < local.width; ++x) {
      const int v = local.data[std::size_t{y} * local.width + x];
      const bool free = v >= 0 && v <= 19;
      const bool occupied = v >= 65;
      if (!free && !occupied) continue;
      const double lx = local.origin.x + (x + 0.5) * local.resolution;
      const double ly = local.origin.y + (y + 0.5) * local.resolution;
      const double wx = sensor_pose.x + c * lx - s * ly;
      const double wy = sensor_pose.y + s * lx + c * ly;
      const long ix = static_cast<long>(std::floor((wx - world.origin.x) / world.resolution));
      const long iy = static_cast<long>(std::floor((wy - world.origin.y) / world.resolution));
      bool any_wall = false;
      bool any_free = false;
      for (long dy = -1; dy <= 1; ++dy) {
        for (long dx = -1; dx <= 1; ++dx) {
          const int w = world_value(ix + dx, iy + dy);
          any_wall = any_wall || w >= 65;
          any_free = any_free || (w >= 0 && w < 65);
        }
      }
      const int w = world_value(ix, iy);
      if (w < 0 && !any_wall) continue;  // the world does not know this cell
      ++a.compared;
      a.occupied_compared += occupied;
      const bool truth_wall = w >= 65;
      const bool agrees = (any_wall && any_free) || truth_wall == occupied;
      a.agreeing += agrees;
      a.occupied_agreeing += occupied && agrees;
    }
  }
  return a;
}

}  // namespace sensornet::testing

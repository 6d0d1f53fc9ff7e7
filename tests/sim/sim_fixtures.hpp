#pragma once
// Shared worlds for the simulation tests.

#include <memory>

#include "sensornet/sim/world.hpp"

namespace sensornet::sim::simtest {

// An open room 8 x 8 m (0.05 m cells, origin (-4, -4)): walls are the border cells and a
// wall column starting at x = 3.0 (cells ix >= 140).
inline std::shared_ptr<World> room() {
  OccupancyGrid g;
  g.resolution = 0.05;
  g.width = 160;
  g.height = 160;
  g.origin = {-4.0, -4.0, 0.0};
  g.data.assign(std::size_t{160} * 160, OccupancyGrid::kFree);
  for (uint32_t iy = 0; iy < 160; ++iy) {
    for (uint32_t ix = 0; ix < 160; ++ix) {
      if (ix == 0 || iy == 0 || iy == 159 || ix >= 140) g.data[iy * 160 + ix] = 100;
    }
  }
  return std::make_shared<World>(g);
}

}  // namespace sensornet::sim::simtest

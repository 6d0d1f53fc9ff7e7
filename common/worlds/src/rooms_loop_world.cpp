#include "sensornet/worlds/rooms_loop_world.hpp"

#include <cmath>
#include <cstdint>

namespace sensornet::worlds {
namespace {

constexpr double kResolution = 0.05;
constexpr double kOriginX = -1.0;
constexpr double kOriginY = -7.5;
constexpr uint32_t kWidth = 200;   // 10 m
constexpr uint32_t kHeight = 180;  // 9 m

// A box [x0, x1) x [y0, y1) in metres; every edge is a multiple of 5 cm, and the
// cell bounds are rounded so that floating-point noise cannot move an edge by a cell.
struct Box {
  double x0, y0, x1, y1;
};

void fill(OccupancyGrid& g, const Box& b, int8_t value) {
  const auto cell = [](double v, double origin) {
    return static_cast<long>(std::lround((v - origin) / kResolution));
  };
  const long ix0 = cell(b.x0, kOriginX);
  const long ix1 = cell(b.x1, kOriginX);
  const long iy0 = cell(b.y0, kOriginY);
  const long iy1 = cell(b.y1, kOriginY);
  for (long iy = iy0; iy < iy1; ++iy) {
    for (long ix = ix0; ix < ix1; ++ix) {
      if (ix < 0 || iy < 0 || ix >= long{kWidth} || iy >= long{kHeight}) continue;
      g.data[static_cast<std::size_t>(iy) * kWidth + static_cast<std::size_t>(ix)] = value;
    }
  }
}

}  // namespace

OccupancyGrid rooms_loop_grid() {
  OccupancyGrid g;
  g.header.frame_id = "world";
  g.map_id = "rooms-loop";
  g.resolution = kResolution;
  g.width = kWidth;
  g.height = kHeight;
  g.origin = {kOriginX, kOriginY, 0.0};
  g.data.assign(std::size_t{kWidth} * kHeight, OccupancyGrid::kUnknown);
  constexpr int8_t kWall = OccupancyGrid::kOccupied;
  constexpr int8_t kFree = OccupancyGrid::kFree;
  constexpr int8_t kUnknown = OccupancyGrid::kUnknown;

  // Outer walls, 0.15 m, around the free inside.
  fill(g, {-0.45, -6.85, 8.55, 0.95}, kWall);
  fill(g, {-0.30, -6.70, 8.40, 0.80}, kFree);
  // The central block: its walls, nothing known inside.
  fill(g, {1.90, -4.50, 6.20, -1.60}, kWall);
  fill(g, {2.05, -4.35, 6.05, -1.75}, kUnknown);

  // Partitions, each with a 0.9 m doorway centred on the robot's lane.
  fill(g, {3.95, -1.60, 4.10, 0.80}, kWall);    // north corridor, x = 4
  fill(g, {3.95, -0.85, 4.10, 0.05}, kFree);    //   doorway around y = -0.4
  fill(g, {3.95, -6.70, 4.10, -4.50}, kWall);   // south corridor, x = 4
  fill(g, {3.95, -6.05, 4.10, -5.15}, kFree);   //   doorway around y = -5.6
  fill(g, {-0.30, -3.05, 1.90, -2.90}, kWall);  // west corridor, y = -3
  fill(g, {0.35, -3.05, 1.25, -2.90}, kFree);   //   doorway around x = 0.8
  fill(g, {6.20, -3.05, 8.40, -2.90}, kWall);   // east corridor, y = -3
  fill(g, {6.85, -3.05, 7.75, -2.90}, kFree);   //   doorway around x = 7.3

  // Furniture, all at least 0.5 m off the lane: corners, edges and short walls that a
  // scan can be registered on (a bare corridor is degenerate along its length).
  // North-west room.
  fill(g, {2.60, 0.15, 3.40, 0.55}, kWall);     // table by the north wall
  fill(g, {-0.30, -2.60, 0.05, -1.80}, kWall);  // cabinet on the west wall
  // North-east room.
  fill(g, {5.15, 0.20, 5.45, 0.50}, kWall);    // pillar
  fill(g, {4.60, -1.60, 5.60, -1.25}, kWall);  // desk against the block
  fill(g, {8.00, -2.30, 8.40, -1.30}, kWall);  // shelf on the east wall
  // South-east room.
  fill(g, {4.80, -6.55, 5.80, -6.20}, kWall);  // table by the south wall
  fill(g, {6.35, -4.40, 6.70, -4.05}, kWall);  // box by the block's corner
  fill(g, {8.05, -5.00, 8.40, -4.00}, kWall);  // cabinet on the east wall
  // South-west room.
  fill(g, {1.00, -6.70, 2.20, -6.35}, kWall);   // cabinet on the south wall
  fill(g, {2.80, -5.00, 3.10, -4.70}, kWall);   // pillar
  fill(g, {-0.30, -4.60, 0.20, -3.80}, kWall);  // table on the west wall
  return g;
}

}  // namespace sensornet::worlds

#pragma once
// The "loop of rooms" world of the original experiment (docs: background.md): four rooms
// around a central block, joined by doorways, so a robot can drive a closed loop through
// all four and a sensor stands in each room's corner. The original building's plan was
// not published; this is a plausible one with the published sensor positions near its
// corners ((0, -0.5), (8.1, 0.5), (8.1, -6.4), (0, -5.9) m; y negative, as there).
//
// Plan (world frame, metres; walls 0.15 m thick, 5 cm cells):
//   free inside  x in [-0.3, 8.4], y in [-6.7, 0.8]   (8.7 m x 7.5 m)
//   central block x in [1.9, 6.2], y in [-4.5, -1.6]  (its walls; inside unknown)
//   corridors 2.2-2.4 m wide around it; the robot's lane is their middle:
//     north y = -0.4, south y = -5.6, west x = 0.8, east x = 7.3
//   partitions with 0.9 m doorways centred on the lane: x = 4.0 across the north and
//   south corridors, y = -3.0 across the west and east ones -> four L-shaped rooms
//   furniture (tables, cabinets, pillars) off the lane, so scans have structure
// Outside the building and inside the block the cells are unknown (-1).
//
// Deterministic: the same grid, bit for bit, every time (deploy/scenarios/worlds/ holds
// it as PGM + YAML; a test checks that the committed files are what this produces).

#include "sensornet/messages/occupancy_grid.hpp"

namespace sensornet::worlds {

// 200 x 180 cells of 0.05 m, origin (-1, -7.5): x in [-1, 9], y in [-7.5, 1.5].
OccupancyGrid rooms_loop_grid();

}  // namespace sensornet::worlds

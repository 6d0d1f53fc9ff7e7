#pragma once
// Ground truth for the simulation: walls from an occupancy grid, plus moving walkers.
//
// Ray casting is exact on the grid: the ray visits every cell it passes through
// (J. Amanatides and A. Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing",
// Eurographics 1987) and stops at the first wall cell; the distance returned is where the
// ray crosses into that cell's boundary (not the cell centre). A ray passing exactly
// through a cell corner is tested against both cells that share the corner, so a diagonal
// chain of corner-touching wall cells is not a gap. A ray starting inside a wall cell
// returns 0. Outside the grid is empty space.

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/sim/walker.hpp"

namespace sensornet::sim {

struct WorldOptions {
  int occupied_threshold = 65;   // cells with value >= this are walls (1..100)
  bool unknown_is_wall = false;  // -1 cells: free but unknown (default) or walls
};

struct Bounds {
  double min_x = 0.0;  // world frame, axis-aligned box around the grid
  double min_y = 0.0;
  double max_x = 0.0;
  double max_y = 0.0;
};

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

class World {
 public:
  // Throws std::invalid_argument for a grid with resolution <= 0, data.size() !=
  // width*height, or a threshold outside 1..100.
  explicit World(const OccupancyGrid& grid, WorldOptions options = {});

  // Inside the grid's area.
  bool inside(double x, double y) const;
  // A wall cell at (x, y) (false outside the grid).
  bool occupied(double x, double y) const;
  // A -1 cell at (x, y) (false outside the grid).
  bool unknown(double x, double y) const;
  Bounds bounds() const;
  double resolution() const { return resolution_; }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  bool wall_cell(int64_t ix, int64_t iy) const;

  // Distance from (x, y) along `angle` (world frame, rad) to the first wall, or kNoHit
  // (+infinity) if none within max_range.
  double cast(double x, double y, double angle, double max_range) const;
  // Walls and walkers at time t (seconds): the nearest wins.
  double cast(double x, double y, double angle, double max_range, double t) const;
  // Walkers alone at time t: the distance to the nearest, or kNoHit. The walls do not move,
  // so a sensor that stands still casts them once and only this per scan.
  double cast_walkers(double x, double y, double angle, double max_range, double t) const;

  void add_walker(Walker walker);  // validated
  const std::vector<Walker>& walkers() const { return walkers_; }
  void clear_walkers() { walkers_.clear(); }

 private:
  // Grid-frame coordinates (metres from the origin corner, unrotated).
  Point2D to_grid(double x, double y) const;
  std::optional<std::pair<int64_t, int64_t>> cell_of(double x, double y) const;

  double resolution_ = 0.0;
  uint32_t width_ = 0;
  uint32_t height_ = 0;
  Pose2D origin_;
  double cos_ = 1.0;
  double sin_ = 0.0;
  std::vector<uint8_t> wall_;     // 1 = wall
  std::vector<uint8_t> unknown_;  // 1 = -1 in the source grid
  std::vector<Walker> walkers_;
};

}  // namespace sensornet::sim

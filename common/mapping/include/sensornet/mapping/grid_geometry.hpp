#pragma once
// GridGeometry: where a regular 2-D grid of square cells sits in the world.
//
// Conventions are the ROS nav_msgs/OccupancyGrid ones (see
// sensornet/messages/occupancy_grid.hpp), so a grid converts to and from the message
// without reindexing:
//  * `origin` is the pose of the lower-left corner of cell (0,0) in the world (map) frame;
//    the grid's +x axis points along origin.theta. Most maps have theta == 0, but map_server
//    YAML files may carry a yaw, so it is honoured rather than silently dropped.
//  * cell (x, y) covers the half-open square [x, x+1) x [y, y+1) in "grid units" (cells,
//    measured from the origin along the grid axes); a point exactly on a boundary belongs to
//    the cell above / to the right (floor convention).
//  * storage is row-major starting at cell (0,0): index = y * width + x.
//
// The hot conversions are inline: the inverse sensor model calls them once per beam.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "sensornet/messages/common.hpp"

namespace sensornet::mapping {

struct CellIndex {
  int x = 0;
  int y = 0;
  bool operator==(const CellIndex&) const = default;
};

class GridGeometry {
 public:
  GridGeometry() = default;
  // Throws std::invalid_argument if resolution is not finite and > 0, width/height are not
  // in [1, kMaxCells], width*height exceeds kMaxCellCount, or the origin is not finite.
  GridGeometry(double resolution, const Pose2D& origin, int width, int height);

  // Largest side accepted (2^20 cells = 52 km at 5 cm) and largest total cell count
  // (2^28 cells, 1.5 GiB of log-odds + stamps): keeps every index computation in range.
  static constexpr int kMaxCells = 1 << 20;
  static constexpr std::size_t kMaxCellCount = std::size_t{1} << 28;

  double resolution() const { return resolution_; }
  const Pose2D& origin() const { return origin_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t size() const {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  }

  // World (map frame) point -> continuous grid units (cells from the origin, grid axes).
  Point2D world_to_grid(const Point2D& world) const {
    const double dx = world.x - origin_.x;
    const double dy = world.y - origin_.y;
    return {(cos_ * dx + sin_ * dy) * inv_resolution_, (-sin_ * dx + cos_ * dy) * inv_resolution_};
  }
  // Continuous grid units -> world point.
  Point2D grid_to_world(const Point2D& grid) const {
    const double gx = grid.x * resolution_;
    const double gy = grid.y * resolution_;
    return {origin_.x + cos_ * gx - sin_ * gy, origin_.y + sin_ * gx + cos_ * gy};
  }

  // The cell containing a world point (floor convention). May lie outside the grid: check
  // contains(). Non-finite or absurdly far points (beyond +-2^30 cells) return
  // kInvalidCell, which contains() rejects.
  CellIndex world_to_cell(const Point2D& world) const;
  static constexpr CellIndex kInvalidCell{-(1 << 30), -(1 << 30)};

  // World coordinates of a cell's centre and of its lower-left corner.
  Point2D cell_center(const CellIndex& c) const { return grid_to_world({c.x + 0.5, c.y + 0.5}); }
  Point2D cell_corner(const CellIndex& c) const {
    return grid_to_world({static_cast<double>(c.x), static_cast<double>(c.y)});
  }

  bool contains(const CellIndex& c) const {
    return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_;
  }
  bool contains_world(const Point2D& world) const { return contains(world_to_cell(world)); }

  // Row-major index; precondition contains(c).
  std::size_t index(const CellIndex& c) const {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(c.x);
  }
  // Inverse of index(); precondition i < size().
  CellIndex cell(std::size_t i) const {
    const auto w = static_cast<std::size_t>(width_);
    return {static_cast<int>(i % w), static_cast<int>(i / w)};
  }

  bool operator==(const GridGeometry& o) const {
    return resolution_ == o.resolution_ && origin_ == o.origin_ && width_ == o.width_ &&
           height_ == o.height_;
  }

 private:
  double resolution_ = 1.0;
  double inv_resolution_ = 1.0;
  Pose2D origin_;
  double cos_ = 1.0;
  double sin_ = 0.0;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace sensornet::mapping

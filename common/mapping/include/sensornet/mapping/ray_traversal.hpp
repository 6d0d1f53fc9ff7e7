#pragma once
// Exact cell traversal of a line segment over a square grid.
//
// J. Amanatides and A. Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing",
// Eurographics 1987, pp. 3-10. The ray is parametrised p(t) = from + t * (to - from),
// t in [0, 1]; tMaxX / tMaxY are the parameters at which it next crosses a vertical /
// horizontal cell boundary, and each step moves into the neighbour across whichever comes
// first. This visits exactly the cells the segment passes through, in order, with no
// sampling step to tune (the "step along the ray every h metres" approach either skips
// cells the ray clips or visits cells twice) and one comparison plus one multiply-add per
// cell, no division in the loop.
//
// Which cells are "crossed" (all coordinates in grid units, see grid_geometry.hpp; cell
// (x, y) is the half-open square [x, x+1) x [y, y+1)):
//  * a cell is visited iff the segment runs through its interior or along its edge for a
//    positive length; cells the segment only touches at a single point are not visited.
//    In particular a segment through a lattice corner steps diagonally (both axes at once)
//    instead of visiting one of the two cells that only share the corner point.
//  * a segment that starts on a boundary and moves away from a cell does not visit that
//    cell: from x = 2.0 towards -x the first cell is x = 1. Symmetrically a segment ending
//    on a boundary ends in the cell it arrives from (to x = 2.0 from the left: last cell 1).
//  * a segment lying exactly on a grid line is assigned to the cells above / to the right
//    (floor convention), as is a zero-length segment: it visits the one cell containing it.
//  * the number of steps is fixed up front (|dx cells| + |dy cells|), so rounding near a
//    lattice corner can at worst visit one extra corner cell; it can never overshoot the
//    end cell or loop forever. Ties are exact for dyadic inputs (e.g. 0.25-cell offsets).
//  * inputs that are not finite or beyond +-2^30 cells produce no cells (valid() false).
//
// Cells outside any particular grid are visited too: clipping is the caller's business
// (the inverse sensor model skips them with GridGeometry::contains).

#include <cmath>
#include <cstdlib>
#include <vector>

#include "sensornet/mapping/grid_geometry.hpp"

namespace sensornet::mapping {

class SegmentTraversal {
 public:
  static constexpr double kMaxCoordinate = 1 << 30;

  // `from` and `to` in grid units (GridGeometry::world_to_grid).
  SegmentTraversal(const Point2D& from, const Point2D& to) {
    if (!(std::abs(from.x) < kMaxCoordinate && std::abs(from.y) < kMaxCoordinate &&
          std::abs(to.x) < kMaxCoordinate && std::abs(to.y) < kMaxCoordinate)) {
      return;  // also rejects NaN
    }
    valid_ = true;
    init_axis(from.x, to.x, cell_.x, step_x_, remaining_x_, next_x_, inv_x_, origin_x_);
    init_axis(from.y, to.y, cell_.y, step_y_, remaining_y_, next_y_, inv_y_, origin_y_);
    last_ = {cell_.x + step_x_ * remaining_x_, cell_.y + step_y_ * remaining_y_};
    t_max_x_ = step_x_ == 0 ? kInfinity : (next_x_ - origin_x_) * inv_x_;
    t_max_y_ = step_y_ == 0 ? kInfinity : (next_y_ - origin_y_) * inv_y_;
  }

  bool valid() const { return valid_; }
  // Current cell; meaningful only if valid().
  const CellIndex& cell() const { return cell_; }
  // The segment's last cell (where a range beam's hit is recorded); valid() only.
  const CellIndex& last_cell() const { return last_; }
  // True when cell() is the last cell of the segment (also when !valid()).
  bool at_end() const { return (remaining_x_ | remaining_y_) == 0; }
  // Boundary crossings left before the end cell (a diagonal step consumes two).
  int remaining_crossings() const { return remaining_x_ + remaining_y_; }

  // Move to the next cell; precondition !at_end().
  void advance() {
    // Step the axis whose boundary is crossed first, both on an exact tie. An exhausted
    // axis is never stepped, which is what bounds the walk to the end cell whatever the
    // rounding. (A branchless version of this choice measured ~2x slower in bench/mapping:
    // it puts compare -> select -> recompute t on the critical path of every step, while
    // the branch predictor learns the regular x/y step pattern of a straight line.)
    const bool x_first = remaining_y_ == 0 || (remaining_x_ != 0 && t_max_x_ < t_max_y_);
    const bool y_first = remaining_x_ == 0 || (remaining_y_ != 0 && t_max_y_ < t_max_x_);
    if (x_first || !y_first) step_x();  // neither first: exact tie -> diagonal step
    if (y_first || !x_first) step_y();
  }

 private:
  static constexpr double kInfinity = HUGE_VAL;

  void step_x() {
    cell_.x += step_x_;
    next_x_ += step_x_;
    --remaining_x_;
    t_max_x_ = (next_x_ - origin_x_) * inv_x_;  // recomputed, not accumulated: no drift
  }
  void step_y() {
    cell_.y += step_y_;
    next_y_ += step_y_;
    --remaining_y_;
    t_max_y_ = (next_y_ - origin_y_) * inv_y_;
  }

  static void init_axis(double a, double b, int& cell, int& step, int& remaining, double& next,
                        double& inv, double& origin) {
    origin = a;
    const double d = b - a;
    if (d > 0.0) {
      step = 1;
      cell = static_cast<int>(std::floor(a));
      // ending on a boundary: the cell before it
      remaining = static_cast<int>(std::ceil(b)) - 1 - cell;
      next = cell + 1.0;
      inv = 1.0 / d;
    } else if (d < 0.0) {
      step = -1;
      cell = static_cast<int>(std::ceil(a)) - 1;  // starting on a boundary: the cell beyond
      remaining = cell - static_cast<int>(std::floor(b));
      next = static_cast<double>(cell);
      inv = 1.0 / d;
    } else {
      step = 0;
      cell = static_cast<int>(std::floor(a));
      next = 0.0;
      inv = 0.0;
      remaining = 0;
    }
  }

  bool valid_ = false;
  CellIndex cell_;
  CellIndex last_;
  int step_x_ = 0;
  int step_y_ = 0;
  int remaining_x_ = 0;
  int remaining_y_ = 0;
  double next_x_ = 0.0;  // next boundary coordinate on each axis
  double next_y_ = 0.0;
  double inv_x_ = 0.0;  // 1 / (to - from) per axis
  double inv_y_ = 0.0;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  double t_max_x_ = kInfinity;
  double t_max_y_ = kInfinity;
};

// Calls visit(CellIndex) for every cell of the segment, in order; returns the count.
template <typename Visit>
int for_each_segment_cell(const Point2D& from, const Point2D& to, Visit&& visit) {
  SegmentTraversal t(from, to);
  if (!t.valid()) return 0;
  int count = 1;
  visit(t.cell());
  while (!t.at_end()) {
    t.advance();
    visit(t.cell());
    ++count;
  }
  return count;
}

// The cells of a segment given in grid units, in order.
std::vector<CellIndex> segment_cells(const Point2D& from, const Point2D& to);

// The cells of a segment given in world coordinates, in order, including cells outside the
// grid (use GridGeometry::contains to filter).
std::vector<CellIndex> ray_cells(const GridGeometry& geometry, const Point2D& world_from,
                                 const Point2D& world_to);

}  // namespace sensornet::mapping

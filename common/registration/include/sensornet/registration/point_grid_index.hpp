#pragma once
// A nearest-neighbour index over 2D points: uniform grid buckets (a hash of occupied cells
// into one sorted index array). Nearest-neighbour queries search rings of cells outward
// from the query's cell and stop as soon as no farther ring can hold a closer point, so a
// query costs a few cell look-ups when the cell size is near the point spacing.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet::registration {

struct Neighbour {
  std::size_t index = 0;  // into the indexed points
  double squared_distance = 0.0;
};

class PointGridIndex {
 public:
  // Copies the points. Throws std::invalid_argument unless cell_size > 0 and finite.
  PointGridIndex(const std::vector<Point2D>& points, double cell_size);

  // The closest point within max_distance (inclusive), or std::nullopt.
  std::optional<Neighbour> nearest(const Point2D& query, double max_distance) const;

  // Up to k closest points within radius (inclusive), closest first. A query that is one
  // of the indexed points finds itself first (distance 0).
  std::vector<Neighbour> k_nearest(const Point2D& query, std::size_t k, double radius) const;

  const std::vector<Point2D>& points() const { return points_; }
  double cell_size() const { return cell_size_; }
  bool empty() const { return points_.empty(); }

 private:
  struct Range {
    uint32_t begin = 0;
    uint32_t end = 0;
  };
  int64_t cell_coord(double v) const;
  const Range* cell(int64_t ix, int64_t iy) const;

  std::vector<Point2D> points_;
  double cell_size_;
  std::vector<uint32_t> order_;  // point indices grouped by cell
  std::unordered_map<uint64_t, Range> cells_;
};

}  // namespace sensornet::registration

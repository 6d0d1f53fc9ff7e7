#pragma once
// A nearest-neighbour index over 2D points: uniform grid buckets, each listing its points in
// index order, so points can be added one by one and the index stays the one built from all
// of them at once. The buckets are found through a dense table over the points' bounding
// box (grown as points arrive), or a hash of occupied cells when the box would be far
// larger than the points need (points scattered over kilometres): the hash look-up was a
// tenth of robot_node's time on the raw Intel log. Nearest-neighbour queries search rings
// of cells outward from the query's cell and stop as soon as no farther ring can hold a
// closer point, so a query costs a few cell look-ups when the cell size is near the point
// spacing.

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

  // Appends a point (index points().size() before the call). Throws std::invalid_argument
  // for a non-finite point.
  void add(const Point2D& point);

  // The closest point within max_distance (inclusive), or std::nullopt.
  std::optional<Neighbour> nearest(const Point2D& query, double max_distance) const;

  // Up to k closest points within radius (inclusive), closest first. A query that is one
  // of the indexed points finds itself first (distance 0).
  std::vector<Neighbour> k_nearest(const Point2D& query, std::size_t k, double radius) const;

  const std::vector<Point2D>& points() const { return points_; }
  double cell_size() const { return cell_size_; }
  bool empty() const { return points_.empty(); }

 private:
  int64_t cell_coord(double v) const;
  const std::vector<uint32_t>* cell(int64_t ix, int64_t iy) const;
  std::vector<uint32_t>& bucket(int64_t ix, int64_t iy);
  // Makes the dense table cover [x0, x1] x [y0, y1] (cells) with room to grow, or gives it
  // up for the hash when that is too large for `points` points.
  void cover(int64_t x0, int64_t y0, int64_t x1, int64_t y1, std::size_t points);

  std::vector<Point2D> points_;
  double cell_size_;
  std::vector<std::vector<uint32_t>> buckets_;  // point indices, ascending
  // Dense: bucket of cell (ix, iy) is slots_[(iy - y0_) * nx_ + (ix - x0_)] (-1: none).
  bool dense_ = true;
  int64_t x0_ = 0, y0_ = 0, nx_ = 0, ny_ = 0;
  std::vector<int32_t> slots_;
  std::unordered_map<uint64_t, uint32_t> hashed_;  // when !dense_: cell key -> bucket
};

}  // namespace sensornet::registration

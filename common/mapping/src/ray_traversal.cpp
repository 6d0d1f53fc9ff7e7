#include "sensornet/mapping/ray_traversal.hpp"

namespace sensornet::mapping {

std::vector<CellIndex> segment_cells(const Point2D& from, const Point2D& to) {
  std::vector<CellIndex> cells;
  for_each_segment_cell(from, to, [&cells](const CellIndex& c) { cells.push_back(c); });
  return cells;
}

std::vector<CellIndex> ray_cells(const GridGeometry& geometry, const Point2D& world_from,
                                 const Point2D& world_to) {
  return segment_cells(geometry.world_to_grid(world_from), geometry.world_to_grid(world_to));
}

}  // namespace sensornet::mapping

#include "sensornet/mapping/grid_geometry.hpp"

#include <stdexcept>
#include <string>

namespace sensornet::mapping {

GridGeometry::GridGeometry(double resolution, const Pose2D& origin, int width, int height)
    : resolution_(resolution), origin_(origin), width_(width), height_(height) {
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    throw std::invalid_argument("GridGeometry: resolution must be finite and > 0, got " +
                                std::to_string(resolution));
  }
  if (width < 1 || width > kMaxCells) {
    throw std::invalid_argument("GridGeometry: width must be in [1, " + std::to_string(kMaxCells) +
                                "], got " + std::to_string(width));
  }
  if (height < 1 || height > kMaxCells) {
    throw std::invalid_argument("GridGeometry: height must be in [1, " + std::to_string(kMaxCells) +
                                "], got " + std::to_string(height));
  }
  if (size() > kMaxCellCount) {
    throw std::invalid_argument("GridGeometry: width*height = " + std::to_string(size()) +
                                " exceeds " + std::to_string(kMaxCellCount) + " cells");
  }
  if (!(std::isfinite(origin.x) && std::isfinite(origin.y) && std::isfinite(origin.theta))) {
    throw std::invalid_argument("GridGeometry: origin must be finite");
  }
  inv_resolution_ = 1.0 / resolution;
  cos_ = std::cos(origin.theta);
  sin_ = std::sin(origin.theta);
  if (origin.theta == 0.0) {  // keep axis-aligned grids exact (cos(0) is exact, but be explicit)
    cos_ = 1.0;
    sin_ = 0.0;
  }
}

CellIndex GridGeometry::world_to_cell(const Point2D& world) const {
  const Point2D g = world_to_grid(world);
  constexpr double kLimit = 1 << 30;
  if (!(std::abs(g.x) < kLimit && std::abs(g.y) < kLimit)) return kInvalidCell;  // also NaN
  return {static_cast<int>(std::floor(g.x)), static_cast<int>(std::floor(g.y))};
}

}  // namespace sensornet::mapping

#include "sensornet/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace sensornet::sim {

namespace {
// Two boundary crossings closer than this (m) are one crossing through a cell corner.
constexpr double kCornerTolerance = 1e-9;
}  // namespace

World::World(const OccupancyGrid& grid, WorldOptions options)
    : resolution_(grid.resolution),
      width_(grid.width),
      height_(grid.height),
      origin_(grid.origin),
      cos_(std::cos(grid.origin.theta)),
      sin_(std::sin(grid.origin.theta)) {
  if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution)) {
    throw std::invalid_argument("OccupancyGrid.resolution: must be > 0");
  }
  const std::size_t cells = std::size_t{grid.width} * std::size_t{grid.height};
  if (grid.data.size() != cells) {
    throw std::invalid_argument("OccupancyGrid.data: size " + std::to_string(grid.data.size()) +
                                " != width*height " + std::to_string(cells));
  }
  if (options.occupied_threshold < 1 || options.occupied_threshold > 100) {
    throw std::invalid_argument("WorldOptions.occupied_threshold: must be in 1..100");
  }
  if (grid.origin.theta == 0.0) {
    cos_ = 1.0;
    sin_ = 0.0;
  }
  wall_.resize(cells);
  unknown_.resize(cells);
  for (std::size_t i = 0; i < cells; ++i) {
    const int v = grid.data[i];
    const bool unknown = v < 0;
    unknown_[i] = unknown ? 1 : 0;
    wall_[i] = (unknown ? options.unknown_is_wall : v >= options.occupied_threshold) ? 1 : 0;
  }
}

Point2D World::to_grid(double x, double y) const {
  const double dx = x - origin_.x;
  const double dy = y - origin_.y;
  return Point2D{cos_ * dx + sin_ * dy, -sin_ * dx + cos_ * dy};
}

std::optional<std::pair<int64_t, int64_t>> World::cell_of(double x, double y) const {
  const Point2D g = to_grid(x, y);
  const double fx = std::floor(g.x / resolution_);
  const double fy = std::floor(g.y / resolution_);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < static_cast<double>(width_) &&
        fy < static_cast<double>(height_))) {
    return std::nullopt;
  }
  return std::pair{static_cast<int64_t>(fx), static_cast<int64_t>(fy)};
}

bool World::inside(double x, double y) const { return cell_of(x, y).has_value(); }

bool World::wall_cell(int64_t ix, int64_t iy) const {
  if (ix < 0 || iy < 0 || ix >= int64_t{width_} || iy >= int64_t{height_}) return false;
  return wall_[static_cast<std::size_t>(iy) * width_ + static_cast<std::size_t>(ix)] != 0;
}

bool World::occupied(double x, double y) const {
  const auto c = cell_of(x, y);
  return c && wall_cell(c->first, c->second);
}

bool World::unknown(double x, double y) const {
  const auto c = cell_of(x, y);
  return c && unknown_[static_cast<std::size_t>(c->second) * width_ +
                       static_cast<std::size_t>(c->first)] != 0;
}

Bounds World::bounds() const {
  const double w = resolution_ * width_;
  const double h = resolution_ * height_;
  Bounds b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& [gx, gy] : {std::pair{0.0, 0.0}, {w, 0.0}, {0.0, h}, {w, h}}) {
    const double x = origin_.x + cos_ * gx - sin_ * gy;
    const double y = origin_.y + sin_ * gx + cos_ * gy;
    b.min_x = std::min(b.min_x, x);
    b.min_y = std::min(b.min_y, y);
    b.max_x = std::max(b.max_x, x);
    b.max_y = std::max(b.max_y, y);
  }
  return b;
}

double World::cast(double x, double y, double angle, double max_range) const {
  if (width_ == 0 || height_ == 0 || !(max_range >= 0.0)) return kNoHit;
  const Point2D p = to_grid(x, y);
  const double a = angle - origin_.theta;
  const double dx = std::cos(a);
  const double dy = std::sin(a);
  const double res = resolution_;
  const double w = res * width_;
  const double h = res * height_;

  // Clip the ray to the grid's box (slab method).
  double t_enter = 0.0;
  double t_exit = std::numeric_limits<double>::infinity();
  const auto slab = [&](double o, double d, double hi) {
    if (d == 0.0) return o >= 0.0 && o <= hi;
    double t0 = (0.0 - o) / d;
    double t1 = (hi - o) / d;
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
    return true;
  };
  if (!slab(p.x, dx, w) || !slab(p.y, dy, h) || t_enter > t_exit || t_enter > max_range) {
    return kNoHit;
  }

  const int64_t wmax = int64_t{width_} - 1;
  const int64_t hmax = int64_t{height_} - 1;
  const double ex = p.x + t_enter * dx;
  const double ey = p.y + t_enter * dy;
  int64_t ix = std::clamp(static_cast<int64_t>(std::floor(ex / res)), int64_t{0}, wmax);
  int64_t iy = std::clamp(static_cast<int64_t>(std::floor(ey / res)), int64_t{0}, hmax);
  const int64_t step_x = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : 0);
  const int64_t step_y = dy > 0.0 ? 1 : (dy < 0.0 ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Distance from the origin to the boundary the ray leaves cell ix (iy) through; computed
  // from the index each time (no accumulated error).
  const auto next_x = [&](int64_t i) {
    if (step_x == 0) return kInf;
    const double edge = static_cast<double>(step_x > 0 ? i + 1 : i) * res;
    return (edge - p.x) / dx;
  };
  const auto next_y = [&](int64_t i) {
    if (step_y == 0) return kInf;
    const double edge = static_cast<double>(step_y > 0 ? i + 1 : i) * res;
    return (edge - p.y) / dy;
  };

  double t = t_enter;
  for (;;) {
    if (t > max_range) return kNoHit;
    if (wall_cell(ix, iy)) return t;
    const double tx = next_x(ix);
    const double ty = next_y(iy);
    if (std::abs(tx - ty) <= kCornerTolerance) {
      // Through a corner: the ray touches both neighbours sharing it.
      t = std::max(t, std::min(tx, ty));
      if (t > max_range) return kNoHit;
      if (wall_cell(ix + step_x, iy) || wall_cell(ix, iy + step_y)) return t;
      ix += step_x;
      iy += step_y;
    } else if (tx < ty) {
      t = std::max(t, tx);
      ix += step_x;
    } else {
      t = std::max(t, ty);
      iy += step_y;
    }
    if (ix < 0 || iy < 0 || ix > wmax || iy > hmax) return kNoHit;
  }
}

double World::cast(double x, double y, double angle, double max_range, double t) const {
  return std::min(cast(x, y, angle, max_range), cast_walkers(x, y, angle, max_range, t));
}

double World::cast_walkers(double x, double y, double angle, double max_range, double t) const {
  double best = kNoHit;
  if (walkers_.empty()) return best;
  const Point2D origin{x, y};
  const Point2D dir{std::cos(angle), std::sin(angle)};
  for (const Walker& walker : walkers_) {
    const auto d = walker.intersect(origin, dir, t);
    if (d && *d <= max_range && *d < best) best = *d;
  }
  return best;
}

void World::add_walker(Walker walker) {
  walker.validate();
  walkers_.push_back(std::move(walker));
}

}  // namespace sensornet::sim

#include "sensornet/registration/point_grid_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sensornet::registration {
namespace {

uint64_t key(int64_t ix, int64_t iy) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(ix)) << 32U) |
         static_cast<uint64_t>(static_cast<uint32_t>(iy));
}

double sq_dist(const Point2D& a, const Point2D& b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  return dx * dx + dy * dy;
}

// The dense table may hold this many cells per point (and at least kMinDenseCells): a
// submap of a few thousand returns over 30 x 30 m at 0.1 m cells is ~20 per point.
constexpr int64_t kDenseCellsPerPoint = 64;
constexpr int64_t kMinDenseCells = int64_t{1} << 16;

}  // namespace

PointGridIndex::PointGridIndex(const std::vector<Point2D>& points, double cell_size)
    : cell_size_(cell_size) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size)) {
    throw std::invalid_argument("PointGridIndex: cell_size must be > 0 and finite");
  }
  if (points.size() >= std::numeric_limits<uint32_t>::max()) {
    throw std::invalid_argument("PointGridIndex: too many points");
  }
  int64_t x0 = std::numeric_limits<int64_t>::max(), y0 = x0;
  int64_t x1 = std::numeric_limits<int64_t>::min(), y1 = x1;
  for (const Point2D& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw std::invalid_argument("PointGridIndex: non-finite point");
    }
    x0 = std::min(x0, cell_coord(p.x));
    x1 = std::max(x1, cell_coord(p.x));
    y0 = std::min(y0, cell_coord(p.y));
    y1 = std::max(y1, cell_coord(p.y));
  }
  points_.reserve(points.size());
  if (!points.empty()) cover(x0, y0, x1, y1, points.size());
  for (const Point2D& p : points) add(p);
}

void PointGridIndex::add(const Point2D& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
    throw std::invalid_argument("PointGridIndex: non-finite point");
  }
  if (points_.size() >= std::numeric_limits<uint32_t>::max() - 1) {
    throw std::invalid_argument("PointGridIndex: too many points");
  }
  bucket(cell_coord(p.x), cell_coord(p.y)).push_back(static_cast<uint32_t>(points_.size()));
  points_.push_back(p);
}

int64_t PointGridIndex::cell_coord(double v) const {
  // Clamped so that cell arithmetic cannot overflow for points far out.
  constexpr double kLimit = 1e15;
  return static_cast<int64_t>(std::floor(std::clamp(v / cell_size_, -kLimit, kLimit)));
}

void PointGridIndex::cover(int64_t x0, int64_t y0, int64_t x1, int64_t y1, std::size_t points) {
  if (!dense_) return;
  if (nx_ > 0) {
    x0 = std::min(x0, x0_);
    y0 = std::min(y0, y0_);
    x1 = std::max(x1, x0_ + nx_ - 1);
    y1 = std::max(y1, y0_ + ny_ - 1);
  }
  // Room to grow by half the extent on every side, so that a growing map is re-tabled a
  // logarithmic number of times.
  const int64_t mx = (x1 - x0) / 2 + 8;
  const int64_t my = (y1 - y0) / 2 + 8;
  const double w = static_cast<double>(x1 - x0) + 2.0 * static_cast<double>(mx) + 1.0;
  const double h = static_cast<double>(y1 - y0) + 2.0 * static_cast<double>(my) + 1.0;
  const double limit = static_cast<double>(
      std::max(kMinDenseCells, kDenseCellsPerPoint * static_cast<int64_t>(points)));
  if (w * h > limit) {
    // Too sparse for a table: every bucket into the hash, for good.
    dense_ = false;
    for (int64_t iy = 0; iy < ny_; ++iy) {
      for (int64_t ix = 0; ix < nx_; ++ix) {
        const int32_t slot = slots_[static_cast<std::size_t>(iy * nx_ + ix)];
        if (slot >= 0) hashed_.emplace(key(x0_ + ix, y0_ + iy), static_cast<uint32_t>(slot));
      }
    }
    slots_ = {};
    return;
  }
  std::vector<int32_t> slots(static_cast<std::size_t>(w * h), -1);
  const auto nx = static_cast<int64_t>(w);
  const int64_t nx0 = x0 - mx, ny0 = y0 - my;
  for (int64_t iy = 0; iy < ny_; ++iy) {
    for (int64_t ix = 0; ix < nx_; ++ix) {
      const int32_t slot = slots_[static_cast<std::size_t>(iy * nx_ + ix)];
      if (slot >= 0) {
        slots[static_cast<std::size_t>((y0_ + iy - ny0) * nx + (x0_ + ix - nx0))] = slot;
      }
    }
  }
  slots_ = std::move(slots);
  x0_ = nx0;
  y0_ = ny0;
  nx_ = nx;
  ny_ = static_cast<int64_t>(h);
}

std::vector<uint32_t>& PointGridIndex::bucket(int64_t ix, int64_t iy) {
  if (dense_ && (nx_ == 0 || ix < x0_ || iy < y0_ || ix >= x0_ + nx_ || iy >= y0_ + ny_)) {
    cover(ix, iy, ix, iy, points_.size() + 1);
  }
  if (dense_) {
    int32_t& slot = slots_[static_cast<std::size_t>((iy - y0_) * nx_ + (ix - x0_))];
    if (slot < 0) {
      slot = static_cast<int32_t>(buckets_.size());
      buckets_.emplace_back();
    }
    return buckets_[static_cast<std::size_t>(slot)];
  }
  const auto [it, inserted] =
      hashed_.try_emplace(key(ix, iy), static_cast<uint32_t>(buckets_.size()));
  if (inserted) buckets_.emplace_back();
  return buckets_[it->second];
}

const std::vector<uint32_t>* PointGridIndex::cell(int64_t ix, int64_t iy) const {
  if (dense_) {
    if (ix < x0_ || iy < y0_ || ix >= x0_ + nx_ || iy >= y0_ + ny_) return nullptr;
    const int32_t slot = slots_[static_cast<std::size_t>((iy - y0_) * nx_ + (ix - x0_))];
    return slot < 0 ? nullptr : &buckets_[static_cast<std::size_t>(slot)];
  }
  const auto it = hashed_.find(key(ix, iy));
  return it == hashed_.end() ? nullptr : &buckets_[it->second];
}

std::optional<Neighbour> PointGridIndex::nearest(const Point2D& query, double max_distance) const {
  if (points_.empty() || !(max_distance >= 0.0)) return std::nullopt;
  const int64_t cx = cell_coord(query.x);
  const int64_t cy = cell_coord(query.y);
  const auto max_ring = static_cast<int64_t>(std::ceil(max_distance / cell_size_));
  double best = max_distance * max_distance;
  std::optional<Neighbour> found;
  auto visit = [&](int64_t ix, int64_t iy) {
    const std::vector<uint32_t>* c = cell(ix, iy);
    if (c == nullptr) return;
    for (const uint32_t i : *c) {
      const double d = sq_dist(points_[i], query);
      if (d <= best) {
        best = d;
        found = Neighbour{i, d};
      }
    }
  };
  for (int64_t ring = 0; ring <= max_ring; ++ring) {
    // Every point of ring `ring` is at least (ring - 1) cells away from the query.
    if (found && ring >= 1) {
      const double bound = static_cast<double>(ring - 1) * cell_size_;
      if (best <= bound * bound) break;
    }
    if (ring == 0) {
      visit(cx, cy);
      continue;
    }
    for (int64_t dx = -ring; dx <= ring; ++dx) {
      visit(cx + dx, cy - ring);
      visit(cx + dx, cy + ring);
    }
    for (int64_t dy = -ring + 1; dy <= ring - 1; ++dy) {
      visit(cx - ring, cy + dy);
      visit(cx + ring, cy + dy);
    }
  }
  return found;
}

std::vector<Neighbour> PointGridIndex::k_nearest(const Point2D& query, std::size_t k,
                                                 double radius) const {
  std::vector<Neighbour> out;
  if (points_.empty() || k == 0 || !(radius >= 0.0)) return out;
  const double r2 = radius * radius;
  const int64_t x0 = cell_coord(query.x - radius);
  const int64_t x1 = cell_coord(query.x + radius);
  const int64_t y0 = cell_coord(query.y - radius);
  const int64_t y1 = cell_coord(query.y + radius);
  for (int64_t ix = x0; ix <= x1; ++ix) {
    for (int64_t iy = y0; iy <= y1; ++iy) {
      const std::vector<uint32_t>* c = cell(ix, iy);
      if (c == nullptr) continue;
      for (const uint32_t i : *c) {
        const double d = sq_dist(points_[i], query);
        if (d <= r2) out.push_back(Neighbour{i, d});
      }
    }
  }
  const auto by_distance = [](const Neighbour& a, const Neighbour& b) {
    return a.squared_distance < b.squared_distance ||
           (a.squared_distance == b.squared_distance && a.index < b.index);
  };
  if (out.size() > k) {
    std::partial_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(k), out.end(),
                      by_distance);
    out.resize(k);
  } else {
    std::sort(out.begin(), out.end(), by_distance);
  }
  return out;
}

}  // namespace sensornet::registration

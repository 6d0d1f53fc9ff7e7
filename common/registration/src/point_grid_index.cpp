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

}  // namespace

PointGridIndex::PointGridIndex(const std::vector<Point2D>& points, double cell_size)
    : points_(points), cell_size_(cell_size) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size)) {
    throw std::invalid_argument("PointGridIndex: cell_size must be > 0 and finite");
  }
  if (points_.size() >= std::numeric_limits<uint32_t>::max()) {
    throw std::invalid_argument("PointGridIndex: too many points");
  }
  std::vector<std::pair<uint64_t, uint32_t>> keyed;
  keyed.reserve(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Point2D& p = points_[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw std::invalid_argument("PointGridIndex: non-finite point");
    }
    keyed.emplace_back(key(cell_coord(p.x), cell_coord(p.y)), static_cast<uint32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end());
  order_.reserve(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    const auto pos = static_cast<uint32_t>(i);
    auto [it, inserted] = cells_.try_emplace(keyed[i].first, Range{pos, pos});
    it->second.end = pos + 1;
    order_.push_back(keyed[i].second);
  }
}

int64_t PointGridIndex::cell_coord(double v) const {
  return static_cast<int64_t>(std::floor(v / cell_size_));
}

const PointGridIndex::Range* PointGridIndex::cell(int64_t ix, int64_t iy) const {
  const auto it = cells_.find(key(ix, iy));
  return it == cells_.end() ? nullptr : &it->second;
}

std::optional<Neighbour> PointGridIndex::nearest(const Point2D& query, double max_distance) const {
  if (points_.empty() || !(max_distance >= 0.0)) return std::nullopt;
  const int64_t cx = cell_coord(query.x);
  const int64_t cy = cell_coord(query.y);
  const auto max_ring = static_cast<int64_t>(std::ceil(max_distance / cell_size_));
  double best = max_distance * max_distance;
  std::optional<Neighbour> found;
  auto visit = [&](int64_t ix, int64_t iy) {
    const Range* r = cell(ix, iy);
    if (r == nullptr) return;
    for (uint32_t k = r->begin; k < r->end; ++k) {
      const double d = sq_dist(points_[order_[k]], query);
      if (d <= best) {
        best = d;
        found = Neighbour{order_[k], d};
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
      const Range* r = cell(ix, iy);
      if (r == nullptr) continue;
      for (uint32_t j = r->begin; j < r->end; ++j) {
        const double d = sq_dist(points_[order_[j]], query);
        if (d <= r2) out.push_back(Neighbour{order_[j], d});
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

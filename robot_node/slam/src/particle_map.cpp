#include "sensornet/slam/particle_map.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "sensornet/mapping/ray_traversal.hpp"

namespace sensornet::slam {
namespace {

ParticleMap::LogOdds fixed(double p) {
  return static_cast<ParticleMap::LogOdds>(
      std::lround(std::clamp(std::log(p / (1.0 - p)) * 1024.0, -32767.0, 32767.0)));
}

}  // namespace

void MapModel::validate() const {
  auto check = [](bool ok, const char* field, double v) {
    if (!ok) {
      throw std::invalid_argument(std::string("slam.map.") + field +
                                  " out of range: " + std::to_string(v));
    }
  };
  check(resolution > 0.0 && resolution <= 1.0, "resolution", resolution);
  check(p_hit > 0.5 && p_hit < 1.0, "p_hit", p_hit);
  check(p_miss > 0.0 && p_miss < 0.5, "p_miss", p_miss);
  check(p_min > 0.0 && p_min < 0.5, "p_min", p_min);
  check(p_max > 0.5 && p_max < 1.0, "p_max", p_max);
  check(p_occupied > 0.5 && p_occupied < p_max, "p_occupied", p_occupied);
  check(field_sigma > 0.0, "field_sigma", field_sigma);
  check(field_radius >= 1 && field_radius <= 10, "field_radius", field_radius);
}

ParticleMap::ParticleMap(const MapModel& model)
    : resolution_((model.validate(), model.resolution)),
      inv_resolution_(1.0 / model.resolution),
      hit_(fixed(model.p_hit)),
      miss_(fixed(model.p_miss)),
      min_(fixed(model.p_min)),
      max_(fixed(model.p_max)),
      occupied_(fixed(model.p_occupied)),
      radius_(model.field_radius),
      occupancy_(0),
      field_(0) {
  const int w = 2 * radius_ + 1;
  kernel_.resize(static_cast<std::size_t>(w * w));
  for (int dy = -radius_; dy <= radius_; ++dy) {
    for (int dx = -radius_; dx <= radius_; ++dx) {
      const double d2 = (dx * dx + dy * dy) * resolution_ * resolution_;
      kernel_[static_cast<std::size_t>((dy + radius_) * w + dx + radius_)] = static_cast<uint8_t>(
          std::lround(255.0 * std::exp(-d2 / (2.0 * model.field_sigma * model.field_sigma))));
    }
  }
}

void ParticleMap::raise_field(int cx, int cy) {
  const int w = 2 * radius_ + 1;
  for (int dy = -radius_; dy <= radius_; ++dy) {
    for (int dx = -radius_; dx <= radius_; ++dx) {
      const uint8_t k = kernel_[static_cast<std::size_t>((dy + radius_) * w + dx + radius_)];
      // Reading first keeps tiles shared where nothing changes.
      if (field_.get(cx + dx, cy + dy) < k) field_.at(cx + dx, cy + dy) = k;
    }
  }
}

void ParticleMap::recompute_field(int cx, int cy) {
  // An obstacle went away: every cell it reached takes the max over the obstacles
  // still within reach.
  const int w = 2 * radius_ + 1;
  for (int qy = cy - radius_; qy <= cy + radius_; ++qy) {
    for (int qx = cx - radius_; qx <= cx + radius_; ++qx) {
      // A cell whose value is above what the removed obstacle gave it owes it nothing.
      const uint8_t from_removed =
          kernel_[static_cast<std::size_t>((qy - cy + radius_) * w + qx - cx + radius_)];
      const uint8_t now = field_.get(qx, qy);
      if (now > from_removed) continue;
      uint8_t best = 0;
      for (int dy = -radius_; dy <= radius_; ++dy) {
        for (int dx = -radius_; dx <= radius_; ++dx) {
          if (occupancy_.get(qx + dx, qy + dy) > occupied_) {
            best = std::max(best,
                            kernel_[static_cast<std::size_t>((dy + radius_) * w + dx + radius_)]);
          }
        }
      }
      if (now != best) field_.at(qx, qy) = best;
    }
  }
}

void ParticleMap::insert_rays(const Point2D& origin, const std::vector<Point2D>& ends,
                              const std::vector<uint8_t>& hit) {
  thread_local std::vector<std::pair<int, int>> flipped;
  flipped.clear();
  const Point2D start{origin.x * inv_resolution_, origin.y * inv_resolution_};
  // One writable-tile lookup per run of cells in one tile, not per cell.
  int cur_tx = INT_MIN;
  int cur_ty = INT_MIN;
  CowTiles<LogOdds>::Tile* cur = nullptr;
  auto update = [&](const mapping::CellIndex& c, LogOdds delta) {
    const int tx = c.x >> CowTiles<LogOdds>::kBits;
    const int ty = c.y >> CowTiles<LogOdds>::kBits;
    if (cur == nullptr || tx != cur_tx || ty != cur_ty) {
      cur = &occupancy_.writable(tx, ty);
      cur_tx = tx;
      cur_ty = ty;
    }
    LogOdds& v = cur->cells[CowTiles<LogOdds>::offset(c.x, c.y)];
    const bool was = v > occupied_;
    v = static_cast<LogOdds>(std::clamp(v + delta, int{min_}, int{max_}));
    if (was != (v > occupied_)) flipped.emplace_back(c.x, c.y);
  };
  for (std::size_t i = 0; i < ends.size(); ++i) {
    const Point2D end{ends[i].x * inv_resolution_, ends[i].y * inv_resolution_};
    mapping::SegmentTraversal t(start, end);
    if (!t.valid()) continue;
    while (!t.at_end()) {
      update(t.cell(), miss_);
      t.advance();
    }
    update(t.cell(), hit[i] != 0 ? hit_ : miss_);
  }
  // Raises first, then recomputations, so that the latter see every new obstacle.
  for (const auto& [x, y] : flipped) {
    if (occupied(x, y)) raise_field(x, y);
  }
  for (const auto& [x, y] : flipped) {
    if (!occupied(x, y)) recompute_field(x, y);
  }
}

OccupancyGrid ParticleMap::to_occupancy_grid() const {
  OccupancyGrid g;
  g.resolution = resolution_;
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;
  occupancy_.bounds(x0, y0, x1, y1);
  if (x0 >= x1) return g;
  constexpr int kS = CowTiles<LogOdds>::kSize;
  g.width = static_cast<uint32_t>((x1 - x0) * kS);
  g.height = static_cast<uint32_t>((y1 - y0) * kS);
  g.origin = {x0 * kS * resolution_, y0 * kS * resolution_, 0.0};
  g.data.assign(std::size_t{g.width} * g.height, OccupancyGrid::kUnknown);
  for (uint32_t y = 0; y < g.height; ++y) {
    for (uint32_t x = 0; x < g.width; ++x) {
      const LogOdds v =
          occupancy_.get(x0 * kS + static_cast<int>(x), y0 * kS + static_cast<int>(y));
      if (v == 0) continue;  // never observed
      g.data[std::size_t{y} * g.width + x] =
          static_cast<int8_t>(std::lround(100.0 / (1.0 + std::exp(-v / 1024.0))));
    }
  }
  return g;
}

}  // namespace sensornet::slam

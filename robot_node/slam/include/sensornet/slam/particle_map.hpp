#pragma once
// One particle's map: log-odds occupancy plus the likelihood field derived from it
// (Thrun, Burgard & Fox, "Probabilistic Robotics", 6.4), both in copy-on-write tiles.
// The field is kept up to date incrementally: only cells near cells whose occupancy
// changed are touched, so scoring a pose costs one bilinear lookup per beam and no
// per-step distance transform.

#include <cmath>
#include <cstdint>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/slam/cow_tiles.hpp"

namespace sensornet::slam {

struct MapModel {
  double resolution = 0.05;  // m per cell
  double p_hit = 0.7;        // P(occupied | beam ended in the cell)
  double p_miss = 0.4;       // P(occupied | beam passed through)
  double p_min = 0.12;       // clamps: the map can always change its mind
  double p_max = 0.97;
  double p_occupied = 0.6;    // a cell above this counts as an obstacle
  double field_sigma = 0.05;  // m: spread of an obstacle in the likelihood field
  int field_radius = 3;       // cells: reach of an obstacle in the field
  void validate() const;
};

class ParticleMap {
 public:
  using LogOdds = int16_t;  // x 1024; 0: unknown
  explicit ParticleMap(const MapModel& model);

  double resolution() const { return resolution_; }
  double inv_resolution() const { return inv_resolution_; }

  // Inserts one scan taken from `origin`: free cells along each ray, a hit at the end
  // of rays with `hit[i]` set.
  void insert_rays(const Point2D& origin, const std::vector<Point2D>& ends,
                   const std::vector<uint8_t>& hit);

  // Likelihood field in [0, 1] at a world point, bilinear between cell centres.
  double field(double x, double y) const {
    const double u = x * inv_resolution_ - 0.5;
    const double v = y * inv_resolution_ - 0.5;
    const double fu = std::floor(u);
    const double fv = std::floor(v);
    const int i = static_cast<int>(fu);
    const int j = static_cast<int>(fv);
    const double a = u - fu;
    const double b = v - fv;
    double f00;
    double f10;
    double f01;
    double f11;
    using Tiles = CowTiles<uint8_t>;
    if ((i & Tiles::kMask) != Tiles::kMask && (j & Tiles::kMask) != Tiles::kMask) {
      // All four cells in one tile (15 times in 16): one tile lookup, not four.
      const Tiles::Tile* t = field_.find(i >> Tiles::kBits, j >> Tiles::kBits);
      if (t == nullptr) return 0.0;
      const std::size_t o = Tiles::offset(i, j);
      f00 = t->cells[o];
      f10 = t->cells[o + 1];
      f01 = t->cells[o + Tiles::kSize];
      f11 = t->cells[o + Tiles::kSize + 1];
    } else {
      f00 = field_.get(i, j);
      f10 = field_.get(i + 1, j);
      f01 = field_.get(i, j + 1);
      f11 = field_.get(i + 1, j + 1);
    }
    return ((1 - b) * ((1 - a) * f00 + a * f10) + b * ((1 - a) * f01 + a * f11)) * (1.0 / 255.0);
  }
  LogOdds log_odds(int cx, int cy) const { return occupancy_.get(cx, cy); }
  bool occupied(int cx, int cy) const { return occupancy_.get(cx, cy) > occupied_; }
  uint8_t field_cell(int cx, int cy) const { return field_.get(cx, cy); }

  OccupancyGrid to_occupancy_grid() const;

  const CowTiles<LogOdds>& occupancy_tiles() const { return occupancy_; }
  const CowTiles<uint8_t>& field_tiles() const { return field_; }

 private:
  void raise_field(int cx, int cy);
  void recompute_field(int cx, int cy);

  double resolution_;
  double inv_resolution_;
  LogOdds hit_;
  LogOdds miss_;
  LogOdds min_;
  LogOdds max_;
  LogOdds occupied_;
  int radius_;
  std::vector<uint8_t> kernel_;  // (2r+1)^2 field values around an obstacle
  CowTiles<LogOdds> occupancy_;
  CowTiles<uint8_t> field_;
};

}  // namespace sensornet::slam

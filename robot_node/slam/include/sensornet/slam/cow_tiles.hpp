#pragma once
// An unbounded 2D array of cells stored in 32x32 tiles that maps share
// copy-on-write. Copying a CowTiles copies tile pointers only; writing to a tile that
// another copy still holds clones that tile first. After a resampling most particles
// descend from a few ancestors, so most of their tiles stay shared: N particles cost
// the tiles they have changed, not N maps. (Sharing map structure between particles
// is the idea of DP-SLAM, Eliazar & Parr 2003; tiles make it cheap.)
//
// Thread safety: distinct CowTiles objects may be written from different threads
// even when they share tiles (a shared tile is never written, it is cloned).

#include <algorithm>
#include <array>
#include <climits>
#include <cstddef>
#include <memory>
#include <vector>

namespace sensornet::slam {

template <class T>
class CowTiles {
 public:
  static constexpr int kBits = 5;
  static constexpr int kSize = 1 << kBits;
  static constexpr int kMask = kSize - 1;
  struct Tile {
    std::array<T, kSize * kSize> cells;
  };

  explicit CowTiles(T background = T{}) : background_(background) {}

  T get(int cx, int cy) const {
    const Tile* t = find(cx >> kBits, cy >> kBits);
    return t == nullptr ? background_ : t->cells[offset(cx, cy)];
  }
  // A reference to the cell, its tile made private to this object first.
  T& at(int cx, int cy) { return writable(cx >> kBits, cy >> kBits).cells[offset(cx, cy)]; }

  const Tile* find(int tx, int ty) const {
    const int ix = tx - tx0_;
    const int iy = ty - ty0_;
    if (ix < 0 || iy < 0 || ix >= tw_ || iy >= th_) return nullptr;
    return tiles_[static_cast<std::size_t>(iy * tw_ + ix)].get();
  }
  Tile& writable(int tx, int ty) {
    if (tx < tx0_ || ty < ty0_ || tx >= tx0_ + tw_ || ty >= ty0_ + th_) grow_to(tx, ty);
    auto& slot = tiles_[static_cast<std::size_t>((ty - ty0_) * tw_ + (tx - tx0_))];
    if (!slot) {
      slot = std::make_shared<Tile>();
      slot->cells.fill(background_);
    } else if (slot.use_count() > 1) {
      slot = std::make_shared<Tile>(*slot);
    }
    return *slot;
  }
  static std::size_t offset(int cx, int cy) {
    return static_cast<std::size_t>(((cy & kMask) << kBits) | (cx & kMask));
  }

  // Tile-coordinate bounds of the allocated tiles: [x0, x1) x [y0, y1); empty when x0 >= x1.
  void bounds(int& x0, int& y0, int& x1, int& y1) const {
    x0 = y0 = INT_MAX;
    x1 = y1 = INT_MIN;
    for (int y = 0; y < th_; ++y) {
      for (int x = 0; x < tw_; ++x) {
        if (!tiles_[static_cast<std::size_t>(y * tw_ + x)]) continue;
        x0 = std::min(x0, x + tx0_);
        y0 = std::min(y0, y + ty0_);
        x1 = std::max(x1, x + tx0_ + 1);
        y1 = std::max(y1, y + ty0_ + 1);
      }
    }
  }
  std::size_t tile_count() const {
    return static_cast<std::size_t>(
        std::count_if(tiles_.begin(), tiles_.end(), [](const auto& t) { return t != nullptr; }));
  }
  // Tiles no other copy shares.
  std::size_t private_tiles() const {
    return static_cast<std::size_t>(std::count_if(tiles_.begin(), tiles_.end(), [](const auto& t) {
      return t != nullptr && t.use_count() == 1;
    }));
  }
  // Distinct tiles over several maps (for memory accounting).
  static std::size_t distinct_tiles(const std::vector<const CowTiles*>& maps) {
    std::vector<const Tile*> all;
    for (const CowTiles* m : maps) {
      for (const auto& t : m->tiles_) {
        if (t) all.push_back(t.get());
      }
    }
    std::sort(all.begin(), all.end());
    return static_cast<std::size_t>(std::unique(all.begin(), all.end()) - all.begin());
  }

 private:
  void grow_to(int tx, int ty) {
    constexpr int kSlack = 8;  // regrowth is rare once the block covers the area
    if (tw_ == 0) {
      tx0_ = tx - kSlack;
      ty0_ = ty - kSlack;
      tw_ = th_ = 2 * kSlack + 1;
      tiles_.assign(static_cast<std::size_t>(tw_ * th_), nullptr);
      return;
    }
    const int nx0 = tx < tx0_ ? tx - kSlack : tx0_;
    const int ny0 = ty < ty0_ ? ty - kSlack : ty0_;
    const int nx1 = tx >= tx0_ + tw_ ? tx + kSlack + 1 : tx0_ + tw_;
    const int ny1 = ty >= ty0_ + th_ ? ty + kSlack + 1 : ty0_ + th_;
    const int nw = nx1 - nx0;
    std::vector<std::shared_ptr<Tile>> grown(static_cast<std::size_t>(nw * (ny1 - ny0)));
    for (int y = 0; y < th_; ++y) {
      for (int x = 0; x < tw_; ++x) {
        grown[static_cast<std::size_t>((y + ty0_ - ny0) * nw + (x + tx0_ - nx0))] =
            std::move(tiles_[static_cast<std::size_t>(y * tw_ + x)]);
      }
    }
    tiles_ = std::move(grown);
    tx0_ = nx0;
    ty0_ = ny0;
    tw_ = nw;
    th_ = ny1 - ny0;
  }

  T background_;
  int tx0_ = 0;
  int ty0_ = 0;
  int tw_ = 0;
  int th_ = 0;
  std::vector<std::shared_ptr<Tile>> tiles_;
};

}  // namespace sensornet::slam

// Multi-resolution branch-and-bound correlative matching (Olson 2009, Hess et al. 2016).
// See global_search.hpp for the method and its conventions.

#include "sensornet/registration/global_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/parallel/thread_pool.hpp"

namespace sensornet::registration {
namespace {

[[noreturn]] void fail(const char* type, const char* field, const std::string& what, double got) {
  std::ostringstream s;
  s << type << "." << field << ": " << what << " (got " << got << ")";
  throw std::invalid_argument(s.str());
}

void check(bool ok, const char* type, const char* field, const char* what, double got) {
  if (!ok) fail(type, field, what, got);
}

constexpr uint32_t kMaxCell = 255;

// One point per cell of a lattice of resolution r (the centroid of the cell's points):
// the coarse stage gains nothing from several points per cell, and pays for each.
std::vector<Point2D> decimate(const std::vector<Point2D>& points, double r) {
  std::map<std::pair<int64_t, int64_t>, std::pair<Point2D, int>> cells;
  for (const Point2D& p : points) {
    const auto key = std::make_pair(static_cast<int64_t>(std::floor(p.x / r)),
                                    static_cast<int64_t>(std::floor(p.y / r)));
    auto& [sum, n] = cells[key];
    sum.x += p.x;
    sum.y += p.y;
    ++n;
  }
  std::vector<Point2D> out;
  out.reserve(cells.size());
  for (const auto& [key, v] : cells) out.push_back({v.first.x / v.second, v.first.y / v.second});
  return out;
}

// Hess 2016, eq. (7): the step at which the farthest point moves by about one cell.
double angular_step_for(const std::vector<Point2D>& points, double r) {
  double d = 0.0;
  for (const Point2D& p : points) d = std::max(d, std::hypot(p.x, p.y));
  if (d <= r) return M_PI / 4.0;
  return std::acos(1.0 - (r * r) / (2.0 * d * d));
}

struct Node {
  int32_t ix = 0;
  int32_t iy = 0;
  uint32_t heading = 0;
  uint32_t score = 0;  // sum over points, 0..255 each
};

struct Leaf {
  Pose2D pose;
  uint32_t score = 0;
};

bool near_pose(const Pose2D& a, const Pose2D& b, double sep_d, double sep_a) {
  return std::hypot(a.x - b.x, a.y - b.y) < sep_d &&
         std::abs(geometry::wrap_angle(a.theta - b.theta)) < sep_a;
}

// Greedy non-maximum suppression into `kept` (best first, at most `keep`).
void offer_leaf(std::vector<Leaf>& kept, const Leaf& l, std::size_t keep, double sep_d,
                double sep_a) {
  for (const Leaf& k : kept)
    if (k.score >= l.score && near_pose(k.pose, l.pose, sep_d, sep_a)) return;  // suppressed
  // It suppresses the worse kept leaves near it.
  std::erase_if(kept, [&](const Leaf& k) { return near_pose(k.pose, l.pose, sep_d, sep_a); });
  const auto at =
      std::find_if(kept.begin(), kept.end(), [&](const Leaf& k) { return k.score < l.score; });
  kept.insert(at, l);
  if (kept.size() > keep) kept.pop_back();
}

// One branch-and-bound run over a box of translations and a list of headings, keeping
// the best `keep` mutually distinct leaves (greedy non-maximum suppression: each kept
// leaf is the best of those distinct from every better kept one). A node is pruned
// when it cannot beat the worst kept leaf (once `keep` are known), nor, when all of it
// lies near a kept leaf, that leaf.
class Stage {
 public:
  Stage(const PrecomputationGrids& grids, const std::vector<Point2D>& points,
        std::vector<double> headings, int32_t ix0, int32_t ix1, int32_t iy0, int32_t iy1,
        double min_score, std::size_t keep, double sep_d, double sep_a, SearchStats& stats)
      : grids_(grids),
        headings_(std::move(headings)),
        ix0_(ix0),
        ix1_(ix1),
        iy0_(iy0),
        iy1_(iy1),
        keep_(std::max<std::size_t>(keep, 1)),
        sep_d_(sep_d),
        sep_a_(sep_a),
        stats_(stats) {
    scans_.reserve(headings_.size());
    for (double t : headings_) scans_.push_back(grids_.discretize(points, t));
    n_ = points.size();
    min_sum_ = static_cast<uint32_t>(std::ceil(min_score * static_cast<double>(kMaxCell * n_)));
  }

  void run() {
    if (n_ == 0 || ix1_ < ix0_ || iy1_ < iy0_ || headings_.empty()) return;
    const int top = grids_.depth() - 1;
    const int32_t step = int32_t{1} << top;
    std::vector<Node> roots, upper;
    // Roots in 2 x 2 blocks (score4), row by row (the order fixes the tie-breaking).
    for (uint32_t h = 0; h < headings_.size(); ++h) {
      for (int32_t iy = iy0_; iy <= iy1_; iy += 2 * step) {
        for (int32_t ix = ix0_; ix <= ix1_; ix += 2 * step) {
          uint32_t sums[4];
          grids_.score4(scans_[h], ix, iy, step, top, sums);
          roots.push_back({ix, iy, h, sums[0]});
          if (ix + step <= ix1_) roots.push_back({ix + step, iy, h, sums[1]});
          if (iy + step <= iy1_) {
            upper.push_back({ix, iy + step, h, sums[2]});
            if (ix + step <= ix1_) upper.push_back({ix + step, iy + step, h, sums[3]});
          }
        }
        roots.insert(roots.end(), upper.begin(), upper.end());
        upper.clear();
      }
    }
    stats_.root_nodes += roots.size();
    stats_.nodes_scored += roots.size();
    if (top == 0) stats_.leaves_scored += roots.size();
    std::sort(roots.begin(), roots.end(),
              [](const Node& a, const Node& b) { return a.score > b.score; });
    for (const Node& r : roots) {
      if (r.score < min_sum_ || (full() && r.score <= kept_.back().score)) break;
      if (!pruned(r, top)) descend(r, top);
    }
  }

  // Best first.
  const std::vector<Leaf>& kept() const { return kept_; }
  double score(const Leaf& l) const {
    return static_cast<double>(l.score) / static_cast<double>(kMaxCell * n_);
  }

 private:
  bool full() const { return kept_.size() >= keep_; }

  Pose2D pose_of(int32_t ix, int32_t iy, uint32_t h) const {
    const double r = grids_.resolution();
    return {grids_.origin().x + ix * r, grids_.origin().y + iy * r, headings_[h]};
  }

  // Every translation of the node (at its heading) is near `k` (its heading is: see
  // pruned()).
  bool all_near(const Node& n, int level, const Pose2D& k) const {
    const double side = ((int32_t{1} << level) - 1) * grids_.resolution();
    const Pose2D p = pose_of(n.ix, n.iy, n.heading);
    const double dx = std::max(std::abs(p.x - k.x), std::abs(p.x + side - k.x));
    const double dy = std::max(std::abs(p.y - k.y), std::abs(p.y + side - k.y));
    return std::hypot(dx, dy) < sep_d_;
  }

  bool pruned(const Node& n, int level) {
    if (n.score < min_sum_) return true;
    if (full() && n.score <= kept_.back().score) return true;
    // Which kept leaves are near the node's heading, cached per heading until the kept
    // list changes (the wrap_angle's fmod per node and kept leaf was ~5 % of a search).
    HeadingMask& m = near_heading_[n.heading];
    if (m.version != version_) {
      m.version = version_;
      m.bits = 0;
      for (std::size_t i = 0; i < kept_.size(); ++i)
        if (std::abs(geometry::wrap_angle(headings_[n.heading] - kept_[i].pose.theta)) < sep_a_)
          m.bits |= uint64_t{1} << i;
    }
    for (std::size_t i = 0; i < kept_.size(); ++i)
      if ((m.bits >> i & 1U) && n.score <= kept_[i].score && all_near(n, level, kept_[i].pose))
        return true;
    return false;
  }

  void descend(const Node& n, int level) {
    if (level == 0) {
      offer({pose_of(n.ix, n.iy, n.heading), n.score});
      return;
    }
    ++stats_.nodes_expanded;
    const int child_level = level - 1;
    const int32_t s = int32_t{1} << child_level;
    Node children[4];
    int count = 0;
    uint32_t sums[4];
    grids_.score4(scans_[n.heading], n.ix, n.iy, s, child_level, sums);
    for (int32_t dy = 0; dy < 2; ++dy) {
      for (int32_t dx = 0; dx < 2; ++dx) {
        const int32_t ix = n.ix + dx * s;
        const int32_t iy = n.iy + dy * s;
        if (ix > ix1_ || iy > iy1_) continue;
        children[count++] = {ix, iy, n.heading, sums[dy * 2 + dx]};
      }
    }
    stats_.nodes_scored += static_cast<std::size_t>(count);
    if (child_level == 0) stats_.leaves_scored += static_cast<std::size_t>(count);
    // Best first (insertion sort: at most 4).
    for (int i = 1; i < count; ++i)
      for (int j = i; j > 0 && children[j].score > children[j - 1].score; --j)
        std::swap(children[j], children[j - 1]);
    for (int i = 0; i < count; ++i)
      if (!pruned(children[i], child_level)) descend(children[i], child_level);
  }

  void offer(const Leaf& l) {
    offer_leaf(kept_, l, keep_, sep_d_, sep_a_);
    ++version_;  // (even when unchanged: cheap, and leaves are few)
  }

  struct HeadingMask {
    uint64_t version = ~uint64_t{0};
    uint64_t bits = 0;  // kept leaf i is near the heading (candidates <= 64)
  };

  const PrecomputationGrids& grids_;
  std::vector<double> headings_;
  std::vector<DiscreteScan> scans_;
  int32_t ix0_, ix1_, iy0_, iy1_;
  std::size_t keep_;
  double sep_d_, sep_a_;
  SearchStats& stats_;
  std::size_t n_ = 0;
  uint32_t min_sum_ = 0;
  std::vector<Leaf> kept_;
  uint64_t version_ = 0;
  std::vector<HeadingMask> near_heading_ = std::vector<HeadingMask>(headings_.size());
};

std::vector<double> headings_for(const std::optional<SearchWindow>& window, double step) {
  std::vector<double> out;
  if (!window || window->theta_half >= M_PI) {
    const auto n = static_cast<std::size_t>(std::ceil(2.0 * M_PI / step));
    const double d = 2.0 * M_PI / static_cast<double>(n);
    for (std::size_t j = 0; j < n; ++j)
      out.push_back(geometry::wrap_angle(static_cast<double>(j) * d));
    return out;
  }
  const auto m = static_cast<int>(std::ceil(window->theta_half / step));
  for (int j = -m; j <= m; ++j)
    out.push_back(geometry::wrap_angle(window->center.theta + j * step));
  return out;
}

GlobalSearchOptions validated(const GlobalSearchOptions& o, const OccupancyGrid& map) {
  o.validate();
  if (!(map.resolution > 0.0) || !std::isfinite(map.resolution))
    fail("OccupancyGrid", "resolution", "robot map: must be > 0", map.resolution);
  if (map.data.size() != std::size_t{map.width} * map.height)
    fail("OccupancyGrid", "data", "robot map: size must be width * height",
         static_cast<double>(map.data.size()));
  if (std::abs(map.origin.theta) > 1e-9)
    fail("OccupancyGrid", "origin.theta", "robot map: must be 0 (axis-aligned lattice)",
         map.origin.theta);
  GlobalSearchOptions out = o;
  if (out.resolution == 0.0) out.resolution = map.resolution;
  return out;
}

double sigma_for(const GlobalSearchOptions& o, double r) { return std::max(o.blur_sigma, r); }

}  // namespace

void GlobalSearchOptions::validate() const {
  const char* t = "GlobalSearchOptions";
  check(std::isfinite(resolution) && resolution >= 0.0, t, "resolution",
        "must be >= 0 (0 = the robot map's)", resolution);
  check(coarse_factor >= 1 && coarse_factor <= 64, t, "coarse_factor", "must be in [1, 64]",
        coarse_factor);
  check(std::isfinite(angular_step) && angular_step >= 0.0 && angular_step <= M_PI, t,
        "angular_step", "must be in [0, pi] (0 = from the point range)", angular_step);
  check(min_score >= 0.0 && min_score <= 1.0, t, "min_score", "must be in [0, 1]", min_score);
  check(pyramid_depth >= 1 && pyramid_depth <= 16, t, "pyramid_depth", "must be in [1, 16]",
        pyramid_depth);
  check(std::isfinite(blur_sigma) && blur_sigma >= 0.0, t, "blur_sigma", "must be >= 0",
        blur_sigma);
  check(std::isfinite(second_min_distance) && second_min_distance >= 0.0, t, "second_min_distance",
        "must be >= 0", second_min_distance);
  check(second_min_angle >= 0.0 && second_min_angle <= M_PI, t, "second_min_angle",
        "must be in [0, pi]", second_min_angle);
  check(candidates >= 2 && candidates <= 64, t, "candidates", "must be in [2, 64]", candidates);
  check(occupied_threshold >= 1 && occupied_threshold <= 100, t, "occupied_threshold",
        "must be in [1, 100]", occupied_threshold);
  check(partitions >= 1 && partitions <= 64, t, "partitions", "must be in [1, 64]", partitions);
  check(threads >= 0 && threads <= 256, t, "threads", "must be in [0, 256] (0 = hardware)",
        threads);
}

void SearchWindow::validate() const {
  const char* t = "SearchWindow";
  check(std::isfinite(center.x) && std::isfinite(center.y) && std::isfinite(center.theta), t,
        "center", "must be finite", center.x);
  check(std::isfinite(x_half) && x_half >= 0.0, t, "x_half", "must be >= 0", x_half);
  check(std::isfinite(y_half) && y_half >= 0.0, t, "y_half", "must be >= 0", y_half);
  check(theta_half >= 0.0, t, "theta_half", "must be >= 0", theta_half);
}

std::vector<Point2D> occupied_points(const OccupancyGrid& grid, int threshold) {
  std::vector<Point2D> out;
  const double c = std::cos(grid.origin.theta);
  const double s = std::sin(grid.origin.theta);
  for (uint32_t y = 0; y < grid.height; ++y) {
    for (uint32_t x = 0; x < grid.width; ++x) {
      if (grid.data[std::size_t{y} * grid.width + x] < threshold) continue;
      const double lx = (x + 0.5) * grid.resolution;
      const double ly = (y + 0.5) * grid.resolution;
      out.push_back({grid.origin.x + c * lx - s * ly, grid.origin.y + s * lx + c * ly});
    }
  }
  return out;
}

PrecomputationGrids::PrecomputationGrids(const OccupancyGrid& map, double resolution, double sigma,
                                         int depth, int occupied_threshold)
    : resolution_(resolution), origin_{map.origin.x, map.origin.y}, depth_(depth) {
  width_ = std::max<int32_t>(
      1, static_cast<int32_t>(std::ceil(map.width * map.resolution / resolution)));
  height_ = std::max<int32_t>(
      1, static_cast<int32_t>(std::ceil(map.height * map.resolution / resolution)));
  pad_ = (int32_t{1} << (depth - 1)) - 1;
  // Zero margin on every side: a node whose points fall off the canvas takes score()'s
  // per-point clipped path, several times slower. Without it every node within a scan's
  // reach (5.6 m for a URG-04LX) of the high-side edges, and within reach minus the pad
  // of the low-side ones, took it (~10 % of the scoring time on Intel). 32 cells is
  // 6.4 m at the coarse stage's 20 cm; the canvas stays small (76 KB per level on Intel).
  margin_ = 32;
  stride_ = width_ + pad_ + 2 * margin_;
  rows_ = height_ + pad_ + 2 * margin_;
  const auto canvas = static_cast<std::size_t>(stride_) * static_cast<std::size_t>(rows_);
  levels_.assign(static_cast<std::size_t>(depth), std::vector<uint8_t>(canvas, 0));

  // Level 0: max over walls of a Gaussian of the distance to the cell centre (Olson's
  // blurred rasterisation), in 0..255.
  std::vector<Point2D> walls = occupied_points(map, occupied_threshold);
  const double c = std::cos(map.origin.theta);
  const double s = std::sin(map.origin.theta);
  auto& l0 = levels_[0];
  const double reach = 3.0 * sigma;
  const auto k = static_cast<int32_t>(std::ceil(reach / resolution));
  const double inv2s2 = 1.0 / (2.0 * sigma * sigma);
  for (const Point2D& w : walls) {
    // Rotate about the origin back into the axis-aligned lattice (no-op for theta = 0).
    const double rx = w.x - origin_.x;
    const double ry = w.y - origin_.y;
    const double px = c * rx + s * ry;
    const double py = -s * rx + c * ry;
    const auto cx = static_cast<int32_t>(std::floor(px / resolution));
    const auto cy = static_cast<int32_t>(std::floor(py / resolution));
    for (int32_t y = std::max(0, cy - k); y <= std::min(height_ - 1, cy + k); ++y) {
      for (int32_t x = std::max(0, cx - k); x <= std::min(width_ - 1, cx + k); ++x) {
        const double dx = (x + 0.5) * resolution - px;
        const double dy = (y + 0.5) * resolution - py;
        const double d2 = dx * dx + dy * dy;
        if (d2 > reach * reach) continue;
        const auto v = static_cast<uint8_t>(std::lround(kMaxCell * std::exp(-d2 * inv2s2)));
        auto& cell =
            l0[static_cast<std::size_t>(y + pad_ + margin_) * static_cast<std::size_t>(stride_) +
               static_cast<std::size_t>(x + pad_ + margin_)];
        cell = std::max(cell, v);
      }
    }
  }

  // Level h: max over the 2^h x 2^h translations of a node, by doubling:
  // P_h(c) = max(P_{h-1}(c), P_{h-1}(c + s)) along x then y, s = 2^(h-1).
  std::vector<uint8_t> tmp(canvas);
  for (int h = 1; h < depth; ++h) {
    const int32_t sh = int32_t{1} << (h - 1);
    const auto& prev = levels_[static_cast<std::size_t>(h - 1)];
    auto& cur = levels_[static_cast<std::size_t>(h)];
    for (int32_t y = 0; y < rows_; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(stride_);
      for (int32_t x = 0; x < stride_; ++x) {
        const uint8_t a = prev[row + static_cast<std::size_t>(x)];
        const uint8_t b = x + sh < stride_ ? prev[row + static_cast<std::size_t>(x + sh)] : 0;
        tmp[row + static_cast<std::size_t>(x)] = std::max(a, b);
      }
    }
    for (int32_t y = 0; y < rows_; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(stride_);
      const std::size_t up = static_cast<std::size_t>(y + sh) * static_cast<std::size_t>(stride_);
      for (int32_t x = 0; x < stride_; ++x) {
        const uint8_t a = tmp[row + static_cast<std::size_t>(x)];
        const uint8_t b = y + sh < rows_ ? tmp[up + static_cast<std::size_t>(x)] : 0;
        cur[row + static_cast<std::size_t>(x)] = std::max(a, b);
      }
    }
  }
}

std::size_t PrecomputationGrids::memory_bytes() const {
  std::size_t n = 0;
  for (const auto& l : levels_) n += l.capacity();
  return n;
}

DiscreteScan PrecomputationGrids::discretize(const std::vector<Point2D>& points,
                                             double theta) const {
  DiscreteScan d;
  d.theta = theta;
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  d.cx.reserve(points.size());
  d.cy.reserve(points.size());
  d.offset.reserve(points.size());
  d.min_cx = d.min_cy = std::numeric_limits<int32_t>::max();
  d.max_cx = d.max_cy = std::numeric_limits<int32_t>::min();
  for (const Point2D& p : points) {
    const auto x = static_cast<int32_t>(std::floor((c * p.x - s * p.y) / resolution_));
    const auto y = static_cast<int32_t>(std::floor((s * p.x + c * p.y) / resolution_));
    d.cx.push_back(x);
    d.cy.push_back(y);
    d.offset.push_back(y * stride_ + x);
    d.min_cx = std::min(d.min_cx, x);
    d.max_cx = std::max(d.max_cx, x);
    d.min_cy = std::min(d.min_cy, y);
    d.max_cy = std::max(d.max_cy, y);
  }
  return d;
}

bool PrecomputationGrids::inside(const DiscreteScan& scan, int32_t bx, int32_t by) const {
  return bx + scan.min_cx >= 0 && bx + scan.max_cx < stride_ && by + scan.min_cy >= 0 &&
         by + scan.max_cy < rows_;
}

uint32_t PrecomputationGrids::score(const DiscreteScan& scan, int32_t ix, int32_t iy,
                                    int level) const {
  if (scan.cx.empty()) return 0;
  const uint8_t* grid = levels_[static_cast<std::size_t>(level)].data();
  const int32_t bx = ix + pad_ + margin_;
  const int32_t by = iy + pad_ + margin_;
  uint32_t sum = 0;
  if (inside(scan, bx, by)) {
    const uint8_t* base = grid + static_cast<std::ptrdiff_t>(by) * stride_ + bx;
    for (const int32_t o : scan.offset) sum += base[o];
    return sum;
  }
  for (std::size_t i = 0; i < scan.cx.size(); ++i) {
    const int32_t x = bx + scan.cx[i];
    const int32_t y = by + scan.cy[i];
    if (x < 0 || y < 0 || x >= stride_ || y >= rows_) continue;
    sum += grid[static_cast<std::size_t>(y) * static_cast<std::size_t>(stride_) +
                static_cast<std::size_t>(x)];
  }
  return sum;
}

void PrecomputationGrids::score4(const DiscreteScan& scan, int32_t ix, int32_t iy, int32_t d,
                                 int level, uint32_t out[4]) const {
  const int32_t bx = ix + pad_ + margin_;
  const int32_t by = iy + pad_ + margin_;
  if (scan.cx.empty() || !inside(scan, bx, by) || !inside(scan, bx + d, by + d)) {
    out[0] = score(scan, ix, iy, level);
    out[1] = score(scan, ix + d, iy, level);
    out[2] = score(scan, ix, iy + d, level);
    out[3] = score(scan, ix + d, iy + d, level);
    return;
  }
  const uint8_t* b0 = levels_[static_cast<std::size_t>(level)].data() +
                      static_cast<std::ptrdiff_t>(by) * stride_ + bx;
  const uint8_t* b1 = b0 + d;
  const uint8_t* b2 = b0 + static_cast<std::ptrdiff_t>(d) * stride_;
  const uint8_t* b3 = b2 + d;
  uint32_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  for (const int32_t o : scan.offset) {
    s0 += b0[o];
    s1 += b1[o];
    s2 += b2[o];
    s3 += b3[o];
  }
  out[0] = s0;
  out[1] = s1;
  out[2] = s2;
  out[3] = s3;
}

namespace {

// The stages of GlobalSearcher::search(), in order: window, candidates, branch and bound
// (coarse lattice), refinement (fine lattice), selection.

int32_t cell_lo(double v, double o, double r) {
  return static_cast<int32_t>(std::floor((v - o) / r));
}

int32_t cell_hi(double v, double o, double r) {
  return static_cast<int32_t>(std::ceil((v - o) / r));
}

// World extent of the sensor origin's search: it lies in the robot map (and in the
// window, if any).
struct SearchBounds {
  double x0, x1, y0, y1;
  bool empty() const { return x1 < x0 || y1 < y0; }
};

// Window: the robot map's extent, narrowed by the window (a guess never widens it).
SearchBounds search_bounds(const Point2D& map_min, const Point2D& map_max,
                           const std::optional<SearchWindow>& window) {
  SearchBounds b{map_min.x, map_max.x, map_min.y, map_max.y};
  if (window) {
    b.x0 = std::max(b.x0, window->center.x - window->x_half);
    b.x1 = std::min(b.x1, window->center.x + window->x_half);
    b.y0 = std::max(b.y0, window->center.y - window->y_half);
    b.y1 = std::min(b.y1, window->center.y + window->y_half);
  }
  return b;
}

// The coarse stage's input: the points decimated to the coarse lattice, its angular
// step, and its headings dealt round-robin into the partitions (each its own branch and
// bound).
struct CoarseCandidates {
  std::vector<Point2D> points;
  double step = 0.0;
  std::vector<std::vector<double>> partitions;  // headings of each partition
};

// Candidates: the headings (rotations) searched on the coarse lattice, per partition.
CoarseCandidates coarse_candidates(const std::vector<Point2D>& points,
                                   const PrecomputationGrids& coarse,
                                   const GlobalSearchOptions& options,
                                   const std::optional<SearchWindow>& window, SearchStats& stats) {
  CoarseCandidates c;
  const double rc = coarse.resolution();
  c.points = decimate(points, rc);
  stats.points = c.points.size();
  c.step = options.angular_step > 0.0 ? options.angular_step * options.coarse_factor
                                      : angular_step_for(c.points, rc);
  stats.angular_step = c.step;
  const std::vector<double> headings = headings_for(window, c.step);
  stats.headings = headings.size();
  const std::size_t parts = std::max<std::size_t>(
      1, std::min(static_cast<std::size_t>(options.partitions), headings.size()));
  c.partitions.resize(parts);
  for (std::size_t j = 0; j < headings.size(); ++j) c.partitions[j % parts].push_back(headings[j]);
  return c;
}

// Branch and bound: every partition over the coarse lattice in the bounds (on the pool;
// partition p goes to whichever thread is free, the results do not depend on who), then a
// deterministic merge: every partition's candidates in score order (ties: partition, then
// rank), through the same suppression as within a partition.
std::vector<Leaf> branch_and_bound(const PrecomputationGrids& coarse, CoarseCandidates& c,
                                   const SearchBounds& b, const GlobalSearchOptions& options,
                                   parallel::ThreadPool& pool, SearchStats& stats) {
  const double rc = coarse.resolution();
  const Point2D o = coarse.origin();
  const std::size_t parts = c.partitions.size();
  std::vector<SearchStats> part_stats(parts);
  std::vector<std::vector<Leaf>> part_kept(parts);
  const std::size_t keep = static_cast<std::size_t>(options.candidates);
  if (!b.empty()) {
    pool.run(parts, [&](std::size_t p) {
      Stage st(coarse, c.points, std::move(c.partitions[p]), cell_lo(b.x0, o.x, rc),
               std::min(cell_hi(b.x1, o.x, rc), coarse.width() - 1), cell_lo(b.y0, o.y, rc),
               std::min(cell_hi(b.y1, o.y, rc), coarse.height() - 1), options.min_score, keep,
               options.second_min_distance, options.second_min_angle, part_stats[p]);
      st.run();
      part_kept[p] = st.kept();
    });
  }
  struct Tagged {
    Leaf leaf;
    std::size_t part, rank;
  };
  std::vector<Tagged> all;
  for (std::size_t p = 0; p < parts; ++p) {
    stats.root_nodes += part_stats[p].root_nodes;
    stats.nodes_scored += part_stats[p].nodes_scored;
    stats.nodes_expanded += part_stats[p].nodes_expanded;
    stats.leaves_scored += part_stats[p].leaves_scored;
    for (std::size_t i = 0; i < part_kept[p].size(); ++i) all.push_back({part_kept[p][i], p, i});
  }
  std::sort(all.begin(), all.end(), [](const Tagged& x, const Tagged& y) {
    if (x.leaf.score != y.leaf.score) return x.leaf.score > y.leaf.score;
    return x.part != y.part ? x.part < y.part : x.rank < y.rank;
  });
  std::vector<Leaf> kept;
  for (const Tagged& t : all)
    offer_leaf(kept, t.leaf, keep, options.second_min_distance, options.second_min_angle);
  return kept;
}

struct Refined {
  Pose2D pose;
  double score;
};

// Refinement: each coarse candidate re-searched on the fine lattice, one coarse cell and
// one coarse step around it, never outside the bounds or the window's headings.
std::vector<Refined> refinement(const std::vector<Point2D>& points, const CoarseCandidates& c,
                                const std::vector<Leaf>& coarse_kept, double rc,
                                const PrecomputationGrids& fine, const GlobalSearchOptions& options,
                                const std::optional<SearchWindow>& window, const SearchBounds& b,
                                SearchStats& stats) {
  const double rf = fine.resolution();
  const std::vector<Point2D> fine_points = rf < rc ? decimate(points, rf) : c.points;
  const double step_f =
      options.angular_step > 0.0 ? options.angular_step : angular_step_for(fine_points, rf);
  std::vector<Refined> refined;
  for (const Leaf& k : coarse_kept) {
    const Pose2D& p = k.pose;
    std::vector<double> hs = headings_for(SearchWindow{p, rc, rc, c.step}, step_f);
    // Never outside the window (or the map): a guess only narrows the search.
    if (window && window->theta_half < M_PI) {
      std::erase_if(hs, [&](double t) {
        return std::abs(geometry::wrap_angle(t - window->center.theta)) > window->theta_half;
      });
    }
    const Point2D of = fine.origin();
    Stage s(fine, fine_points, std::move(hs),
            std::max(cell_lo(p.x - rc, of.x, rf), cell_hi(b.x0, of.x, rf)),
            std::min(cell_hi(p.x + rc, of.x, rf), cell_lo(b.x1, of.x, rf)),
            std::max(cell_lo(p.y - rc, of.y, rf), cell_hi(b.y0, of.y, rf)),
            std::min(cell_hi(p.y + rc, of.y, rf), cell_lo(b.y1, of.y, rf)), 0.0, 1, 0.0, 0.0,
            stats);
    s.run();
    if (!s.kept().empty()) refined.push_back({s.kept().front().pose, s.score(s.kept().front())});
  }
  return refined;
}

// Selection: the best refined candidate (if it reaches min_score) and the best one
// distinct from it, on the fine scores.
void selection(std::vector<Refined> refined, const GlobalSearchOptions& options,
               GlobalSearchResult& result) {
  std::sort(refined.begin(), refined.end(),
            [](const Refined& a, const Refined& b) { return a.score > b.score; });
  if (refined.empty() || refined.front().score < options.min_score) return;
  result.found = true;
  result.pose = refined.front().pose;
  result.score = refined.front().score;
  for (std::size_t i = 1; i < refined.size(); ++i) {
    const Pose2D& q = refined[i].pose;
    if (std::hypot(q.x - result.pose.x, q.y - result.pose.y) >= options.second_min_distance ||
        std::abs(geometry::wrap_angle(q.theta - result.pose.theta)) >= options.second_min_angle) {
      result.has_second = true;
      result.second_pose = q;
      result.second_score = refined[i].score;
      return;
    }
  }
}

// Threads the partitions can use: at most `partitions`.
unsigned pool_threads(const GlobalSearchOptions& o) {
  const unsigned hw = std::max(1U, std::thread::hardware_concurrency());
  return static_cast<unsigned>(
      std::min(static_cast<std::size_t>(o.partitions),
               o.threads == 0 ? std::size_t{hw} : static_cast<std::size_t>(o.threads)));
}

}  // namespace

GlobalSearcher::GlobalSearcher(const OccupancyGrid& robot_map, const GlobalSearchOptions& options)
    : options_(validated(options, robot_map)),
      map_min_{robot_map.origin.x, robot_map.origin.y},
      map_max_{robot_map.origin.x + robot_map.width * robot_map.resolution,
               robot_map.origin.y + robot_map.height * robot_map.resolution},
      coarse_(robot_map, options_.resolution * options_.coarse_factor,
              sigma_for(options_, options_.resolution * options_.coarse_factor),
              options_.pyramid_depth, options_.occupied_threshold),
      fine_(robot_map, options_.resolution, sigma_for(options_, options_.resolution),
            std::min(options_.pyramid_depth, 3), options_.occupied_threshold),
      pool_(std::make_shared<parallel::ThreadPool>(pool_threads(options_))) {}

GlobalSearchResult GlobalSearcher::search(const OccupancyGrid& local_map,
                                          const std::optional<SearchWindow>& window) const {
  if (!(local_map.resolution > 0.0) ||
      local_map.data.size() != std::size_t{local_map.width} * local_map.height)
    fail("OccupancyGrid", "data", "local map: size must be width * height, resolution > 0",
         static_cast<double>(local_map.data.size()));
  return search(occupied_points(local_map, options_.occupied_threshold), window);
}

GlobalSearchResult GlobalSearcher::search(const std::vector<Point2D>& points,
                                          const std::optional<SearchWindow>& window) const {
  const auto start = std::chrono::steady_clock::now();
  if (window) window->validate();
  GlobalSearchResult result;
  SearchStats& stats = result.stats;
  const SearchBounds bounds = search_bounds(map_min_, map_max_, window);
  CoarseCandidates candidates = coarse_candidates(points, coarse_, options_, window, stats);
  const std::vector<Leaf> coarse_kept =
      branch_and_bound(coarse_, candidates, bounds, options_, *pool_, stats);
  selection(refinement(points, candidates, coarse_kept, coarse_.resolution(), fine_, options_,
                       window, bounds, stats),
            options_, result);
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace sensornet::registration

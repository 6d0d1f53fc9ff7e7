#pragma once
// Global search for a sensor's pose in the robot's map, with no initial guess:
// multi-resolution branch-and-bound correlative scan matching.
//
//   E. Olson, "Real-time correlative scan matching", ICRA 2009: score a rigid
//   transform by summing a rasterised, blurred likelihood of the reference map under
//   the transformed points; search the (x, y, theta) lattice exhaustively, with a
//   low-resolution max-map as an upper bound to skip most of it.
//   W. Hess, D. Kohler, H. Rapp, D. Andor, "Real-time loop closure in 2D LIDAR SLAM",
//   ICRA 2016: precomputation grids (level h cell = max of the likelihood over the
//   2^h x 2^h translations the node covers), so that a node's score is an upper bound
//   of every leaf below it; depth-first branch and bound, best-first children, with
//   the angular step from the maximum point range (dtheta ~ r / d_max).
//
// Frames: the robot map is in the world frame; the local map is in the sensor frame;
// the result is the sensor frame's pose in the world (world_T_sensor). The robot map
// must be axis-aligned (origin.theta = 0, as map_server and our SLAM write it); the
// local map's origin may be any pose in the sensor frame.
//
// Two stages (coarse-to-fine): the whole space is searched on a lattice
// `coarse_factor` times coarser than the robot map, keeping the `candidates` best
// mutually distinct solutions (non-maximum suppression: distinct = at least
// `second_min_distance` apart or `second_min_angle` apart); each is re-searched at
// the robot map's resolution in a window of one coarse cell and one coarse angular
// step around it. Scores are the mean over points of the likelihood (0..1) at the
// fine stage; the best refined one is the answer, the best refined one distinct from
// it the second solution.
//
// Pruning: a node is cut when its bound cannot beat the worst kept candidate (once
// `candidates` are known), or, when it lies entirely near a kept candidate, that
// candidate. The best is thus exact on the coarse lattice; the others are exact up to
// the order in which the suppression saw them (a candidate displaced late may leave
// a slightly worse one in its place).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/occupancy_grid.hpp"

namespace sensornet::parallel {
class ThreadPool;
}  // namespace sensornet::parallel

namespace sensornet::registration {

struct GlobalSearchOptions {
  // m per lattice cell of the final stage; 0 = the robot map's resolution.
  double resolution = 0.0;
  // The first stage searches on a lattice this many times coarser (1 = single stage).
  // 4 (20 cm over a 5 cm map): same accuracy after refinement, ~5x faster than 2.
  int coarse_factor = 4;
  // rad; 0 = from the maximum point range (Hess 2016) at each stage's resolution.
  double angular_step = 0.0;
  // Below this mean likelihood (0..1) nothing is a solution (also prunes from the start).
  double min_score = 0.3;
  // Levels of the coarse stage's precomputation pyramid (coarsest node = 2^(depth-1)
  // cells: 5 at 20 cm gives 3.2 m nodes, like Hess's 7 at 5 cm). The fine stage uses
  // min(depth, 3) (its window is only a few cells).
  int pyramid_depth = 5;
  // Likelihood blur (Gaussian sigma, m); 0 = one cell of each stage's lattice.
  double blur_sigma = 0.0;
  // A second solution is distinct when this far from the best in position (m) ...
  double second_min_distance = 1.0;
  // ... or this far in heading (rad).
  double second_min_angle = 20.0 * M_PI / 180.0;
  // Distinct solutions kept by the coarse stage and refined (best, second, ...): the
  // coarse scores are blurrier than the fine ones and may rank close ones wrongly.
  int candidates = 3;
  // Local and robot map cells with value >= this are walls/points.
  int occupied_threshold = 65;
  // The coarse stage's headings are dealt round-robin into this many partitions, each a
  // branch and bound of its own (own candidates, own bound), merged afterwards in score
  // order (ties: partition, then rank) by the same suppression: the answer depends on
  // this, never on `threads`. Round-robin, not contiguous sectors, so that every
  // partition holds headings next to the true one and reaches a bound about as tight as
  // a single search's (on Intel 2 partitions score ~2 % more nodes than 1). 1 = one
  // partition, a single search (same answers). 2 fits the 2-core target machine;
  // more partitions than threads only costs nodes.
  int partitions = 2;
  // Threads running the partitions (0 = std::thread::hardware_concurrency()); at most
  // `partitions` are used. Any value gives bit-identical results.
  int threads = 0;
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// Narrows the search to center +- half widths (a guess never widens it).
struct SearchWindow {
  Pose2D center;
  double x_half = 0.0;      // m, >= 0
  double y_half = 0.0;      // m, >= 0
  double theta_half = 0.0;  // rad, >= 0; >= pi = every heading
  void validate() const;
};

struct SearchStats {
  std::size_t points = 0;          // sensor points used (after decimation, coarse stage)
  std::size_t headings = 0;        // headings searched in the first stage
  std::size_t root_nodes = 0;      // coarsest-level nodes scored
  std::size_t nodes_scored = 0;    // every node scored, all stages
  std::size_t nodes_expanded = 0;  // inner nodes branched, all stages
  std::size_t leaves_scored = 0;   // level-0 nodes scored, all stages
  double angular_step = 0.0;       // rad, first stage
  double seconds = 0.0;            // wall clock of search()
};

struct GlobalSearchResult {
  bool found = false;  // best score >= min_score
  Pose2D pose;         // world_T_sensor
  double score = 0.0;  // mean likelihood over points, 0..1
  bool has_second = false;
  Pose2D second_pose;
  double second_score = 0.0;
  SearchStats stats;
};

// Occupied cells (value >= threshold) of a grid as points at the cell centres, in the
// grid's frame (origin pose applied).
std::vector<Point2D> occupied_points(const OccupancyGrid& grid, int threshold = 65);

// Points rotated by one heading and discretised to lattice offsets (cells).
struct DiscreteScan {
  double theta = 0.0;
  std::vector<int32_t> cx, cy;  // cell offset of each point from the translation cell
  std::vector<int32_t> offset;  // cy * stride + cx in the pyramid's canvas
  int32_t min_cx = 0, max_cx = 0, min_cy = 0, max_cy = 0;
};

// The precomputation pyramid of Hess 2016 over a likelihood field of the robot map.
// The translation lattice is aligned with the grid: translation cell (ix, iy) is the
// world position origin + (ix, iy) * resolution.
class PrecomputationGrids {
 public:
  PrecomputationGrids(const OccupancyGrid& map, double resolution, double sigma, int depth,
                      int occupied_threshold);

  DiscreteScan discretize(const std::vector<Point2D>& points, double theta) const;
  // Sum over points of level `level` (0 = likelihood itself, 0..255 per point) for
  // the node covering translations [ix, ix + 2^level) x [iy, iy + 2^level).
  uint32_t score(const DiscreteScan& scan, int32_t ix, int32_t iy, int level) const;
  // The same for the four nodes at (ix, iy), (ix + d, iy), (ix, iy + d), (ix + d, iy + d),
  // in that order, in one pass over the points (the four share each point's offset, and
  // four independent sums keep the loads in flight: ~2x faster than four score() calls).
  void score4(const DiscreteScan& scan, int32_t ix, int32_t iy, int32_t d, int level,
              uint32_t out[4]) const;

  int depth() const { return depth_; }
  double resolution() const { return resolution_; }
  Point2D origin() const { return origin_; }
  int32_t width() const { return width_; }  // cells of the likelihood grid
  int32_t height() const { return height_; }
  std::size_t memory_bytes() const;  // of the pyramid's levels

 private:
  double resolution_;
  Point2D origin_;
  int depth_;
  int32_t width_, height_;  // likelihood grid
  int32_t pad_;             // low-side padding of every level: 2^(depth-1) - 1
  int32_t margin_;          // zero cells on every side beyond that (see the constructor)
  int32_t stride_, rows_;   // canvas size
  bool inside(const DiscreteScan& scan, int32_t bx, int32_t by) const;
  std::vector<std::vector<uint8_t>> levels_;
};

class GlobalSearcher {
 public:
  // Precomputes both stages' pyramids from the robot map (world frame).
  GlobalSearcher(const OccupancyGrid& robot_map, const GlobalSearchOptions& options = {});

  GlobalSearchResult search(const OccupancyGrid& local_map,
                            const std::optional<SearchWindow>& window = std::nullopt) const;
  // The same from sensor-frame points.
  GlobalSearchResult search(const std::vector<Point2D>& points,
                            const std::optional<SearchWindow>& window = std::nullopt) const;

  const PrecomputationGrids& coarse() const { return coarse_; }
  const PrecomputationGrids& fine() const { return fine_; }
  const GlobalSearchOptions& options() const { return options_; }
  // The robot map's world extent: where a sensor origin can be found.
  const Point2D& map_min() const { return map_min_; }
  const Point2D& map_max() const { return map_max_; }
  std::size_t memory_bytes() const { return coarse_.memory_bytes() + fine_.memory_bytes(); }

 private:
  GlobalSearchOptions options_;
  Point2D map_min_, map_max_;  // world extent of the robot map
  PrecomputationGrids coarse_;
  PrecomputationGrids fine_;
  // The partitions' threads (sensornet_parallel), started once per searcher; copies share
  // it. A search() while another runs on it runs its partitions on its own thread (same
  // results).
  std::shared_ptr<parallel::ThreadPool> pool_;
};

}  // namespace sensornet::registration

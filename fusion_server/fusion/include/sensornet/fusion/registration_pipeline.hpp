#pragma once
// One registration of a fixed sensor against the robot's map: global search, then ICP,
// then a quality gate that decides whether the result may be trusted.
//
// ICP alone, started from a guess, converges to the nearest local minimum: from a poor
// guess it returns a confidently wrong pose. So the guess (when there is one) only narrows
// a global search that needs none (E. Olson, "Real-time correlative scan matching", ICRA
// 2009; W. Hess et al., "Real-time loop closure in 2D LIDAR SLAM", ICRA 2016; see
// global_search.hpp), ICP (A. Censi, "An ICP variant using a point-to-line metric", ICRA
// 2008; see icp.hpp) refines the match to sub-cell accuracy, and the result is accepted
// only when every check below passes; otherwise the caller retries as the robot's map
// grows.
//
// The checks, each with its own reason so a user can see why a sensor is not locked:
//   points      - the local map has too few walls to say anything;
//   score       - the best global match explains too little of the local map;
//   ambiguous   - a second, distinct solution scores nearly as well (symmetric rooms,
//                 repeated offices): never accept either;
//   icp         - ICP did not converge, or moved far from the global match (the two
//                 disagree, so neither is trusted);
//   unmapped    - too many of the sensor's walls fall where the robot map knows nothing:
//                 the robot has not mapped the sensor's surroundings yet, so a place
//                 that fits may only be the best of the places mapped so far;
//   contradicted - the pose puts sensor walls in ground the robot saw open, or robot
//                 walls where the sensor looked through: a look-alike place, not this
//                 one (the match score only rewards walls on walls, not free on free);
//   overlap     - too few local-map walls lie on robot-map walls after ICP;
//   rms         - the aligned walls do not fit well;
//   degenerate  - the match is unconstrained in some direction (a corridor seen along
//                 its axis: the global search's 1 m ambiguity radius does not catch a
//                 slide of half a metre, the ICP information matrix does);
//   slides      - along the direction ICP constrains least, the correlative score stays
//                 within max_ambiguity of the best over more than max_slide: the match
//                 can slide there (a corridor, a row of doors), whatever J^T W J claims;
//   covariance  - the position or heading standard deviation is too large.

#include <array>
#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sensornet/fusion/field_refinement.hpp"
#include "sensornet/messages/common.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/registration/global_search.hpp"
#include "sensornet/registration/icp.hpp"
#include "sensornet/registration/point_grid_index.hpp"

namespace sensornet::fusion {

// Occupied cells (value >= occupied_threshold) with a 4-neighbour that is free (value <=
// free_threshold) or unknown, at their centres, in the grid's frame: the surfaces walls
// show to open space. ICP aligns these, not every occupied cell: a wall drawn 3 cells thick (a
// map_server map, or noisy returns landing behind a wall in a local map) has no line-like
// neighbourhoods inside it, and its far side is not what either lidar saw.
std::vector<Point2D> surface_points(const OccupancyGrid& grid, int occupied_threshold = 65,
                                    int free_threshold = 25);

struct QualityThresholds {
  std::size_t min_points = 60;         // occupied cells of the local map
  double min_search_score = 0.6;       // mean likelihood of the global match, 0..1
  double max_ambiguity = 0.85;         // second distinct solution's score / best's
  double max_refinement_shift = 0.25;  // m: ICP's move away from the global match
  double max_refinement_turn = 0.09;   // rad (~5 deg)
  double min_overlap = 0.75;           // fraction of local walls on robot walls after ICP
  // Of the sensor's walls: at most this fraction in robot-map cells never observed. The
  // robot's lidar sees farther than a fixed sensor's from the same ground, so once the
  // robot has been where the sensor looks, only what it could not see from its path
  // (behind furniture, into rooms it did not enter) stays unknown.
  double max_unmapped = 0.1;
  // At most this fraction of the sensor's walls in robot-known free ground farther than
  // overlap_distance from a robot wall, and of the robot's walls in the sensor's view in
  // sensor-known free ground as far from a sensor wall. At the true pose only moving
  // things and map errors beyond overlap_distance put them there.
  double max_contradiction = 0.1;
  double overlap_distance = 0.1;  // m: "on a robot wall" = a robot point this close
  double max_rms = 0.06;          // m: point-to-line RMS of ICP's inliers
  double min_degeneracy = 0.005;  // ICP's lambda_min / lambda_max (scaled)
  // m: the farthest a solution along ICP's weakest direction may lie and still score
  // max_ambiguity of the best (registration/score_profile.hpp); the profile is read out to
  // the search's second_min_distance, beyond which the search itself finds a second
  // solution. As far as ICP may move away from the global match (max_refinement_shift).
  double max_slide = 0.25;
  double max_position_sigma = 0.02;  // m: sqrt of the largest xy covariance eigenvalue
  double max_heading_sigma = 0.01;   // rad
  void validate() const;             // std::invalid_argument naming the field
};

enum class RejectReason {
  kNone,
  kTooFewPoints,
  kLowScore,
  kAmbiguous,
  kIcpFailed,
  kUnmapped,
  kContradicted,
  kLowOverlap,
  kHighRms,
  kDegenerate,
  kSlides,
  kUncertain,
};
std::string_view to_string(RejectReason reason);

// The refinement after the global match: ours (point-to-line, icp.hpp), or PCL's ICP or
// GICP (pcl_icp.hpp; only in builds with PCL). Ours is the default: on the csm protocol it
// is more accurate than every PCL variant and 4x faster than PCL's ICP
// (docs/benchmarks.md, iii).
enum class IcpBackend { kOurs, kPclIcp, kPclGicp };
std::string_view to_string(IcpBackend backend);
bool icp_backend_available(IcpBackend backend);

struct RegistrationOptions {
  registration::GlobalSearchOptions search;
  // ICP on map cells: the points sit on a 5 cm lattice, so correspondences flip between
  // neighbours near convergence; steps below 0.1 mm / 0.1 mrad are converged.
  registration::IcpOptions icp = [] {
    registration::IcpOptions o;
    o.max_iterations = 100;
    o.translation_epsilon = 1e-4;
    o.rotation_epsilon = 1e-4;
    return o;
  }();
  IcpBackend icp_backend = IcpBackend::kOurs;
  QualityThresholds gate;
  // Last, sub-cell refinement on the robot walls' likelihood field (field_refinement.hpp),
  // from ICP's pose and from the global match's; the better one is the answer.
  bool refine_on_field = true;
  FieldRefinementOptions field;
  // With a guess, the search covers guess +- these (a guess never widens the search).
  double guess_window_xy = 1.0;      // m: twice the worst guess error measured (0.51 m)
  double guess_window_theta = 0.35;  // rad (20 deg)
  // ICP's target: robot-map walls within this margin of the matched local map's extent.
  double target_margin = 1.0;  // m
  void validate() const;
};

struct RegistrationResult {
  bool accepted = false;
  RejectReason reason = RejectReason::kNone;
  std::string detail;  // human-readable: the failed check with its figure and threshold
  Pose2D pose;         // world_T_sensor (ICP's when it ran, else the global match's)
  std::array<double, 9> covariance{};  // row-major (x, y, theta)
  double search_score = 0.0;           // global match, 0..1
  double second_score = 0.0;           // best distinct other solution (0: none)
  Pose2D search_pose;
  double overlap = 0.0;  // after ICP
  // At the final pose (see QualityThresholds): sensor walls in unobserved robot ground;
  // sensor walls in robot free ground; robot walls in the sensor's free ground.
  double unmapped = 0.0;
  double walls_in_free = 0.0;
  double seen_through = 0.0;
  double rms = 0.0;
  double degeneracy = 0.0;
  double slide = 0.0;        // m: the score's ambiguous extent along ICP's weakest direction
  double field_score = 0.0;  // mean wall likelihood at the final pose (0..1)
  int icp_iterations = 0;
  bool icp_converged = false;
  std::size_t points = 0;
  double search_seconds = 0.0;
  double icp_seconds = 0.0;
};

// Built once per robot map (the precomputation is the expensive part) and used for every
// sensor registered against that map. Not thread-safe for concurrent register_*() calls.
class Registrar {
 public:
  // Throws std::invalid_argument for bad options or a map the search cannot use.
  Registrar(const OccupancyGrid& robot_map, const RegistrationOptions& options = {});

  // The local map is in the sensor frame; the guess (world_T_sensor), when given, narrows
  // the search to guess +- the guess window.
  RegistrationResult register_map(const OccupancyGrid& local_map,
                                  const std::optional<Pose2D>& guess = std::nullopt) const;
  // The same in an explicit window (nullopt: everywhere). ICP aligns `icp_points`
  // (sensor frame, e.g. a ScanMedian's) when given, else the local map's wall surfaces.
  RegistrationResult register_map_in(const OccupancyGrid& local_map,
                                     const std::optional<registration::SearchWindow>& window,
                                     const std::vector<Point2D>* icp_points = nullptr) const;
  // The same from sensor-frame points (e.g. a batch of scans): they serve both stages.
  RegistrationResult register_points(
      const std::vector<Point2D>& points,
      const std::optional<registration::SearchWindow>& window = std::nullopt) const;

  std::optional<registration::SearchWindow> window_around(const Pose2D& guess) const;
  const RegistrationOptions& options() const { return options_; }
  const std::vector<Point2D>& robot_points() const { return robot_points_; }
  double precompute_seconds() const { return precompute_seconds_; }

 private:
  RegistrationResult register_impl(const std::vector<Point2D>& search_points,
                                   const std::vector<Point2D>& icp_points,
                                   const std::optional<registration::SearchWindow>& window,
                                   const OccupancyGrid* local_map) const;
  void measure_consistency(RegistrationResult& r, const std::vector<Point2D>& icp_points,
                           const std::vector<Point2D>& target,
                           const OccupancyGrid* local_map) const;

  std::chrono::steady_clock::time_point built_;  // first: times the members after it
  RegistrationOptions options_;
  registration::GlobalSearcher searcher_;
  OccupancyGrid robot_map_;  // its cells: observed or not, free or not
  std::vector<Point2D> robot_points_;
  registration::PointGridIndex robot_index_;
  LikelihoodField field_;
  double precompute_seconds_ = 0.0;
};

}  // namespace sensornet::fusion

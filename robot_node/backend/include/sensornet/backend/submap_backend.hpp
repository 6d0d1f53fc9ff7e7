#pragma once
// The SLAM back end behind robot_node's FastSLAM front end: submaps, a pose graph of scan
// and submap nodes, loop closure by branch-and-bound scan matching against finished
// submaps, and robust sparse optimisation in the background (W. Hess, D. Kohler, H. Rapp,
// D. Andor, "Real-time loop closure in 2D LIDAR SLAM", ICRA 2016; the graph and its
// optimiser: sensornet_pose_graph; the matcher: sensornet_registration's GlobalSearcher).
//
// The front end hands over every scan with its pose in the front end's own frame. Only
// relative motions between consecutive scans are trusted (a particle filter's best
// particle may switch hypotheses between steps: callers give the motion along one
// particle's own path, see FrontEndScan::motion). No DDS.
//
// Per scan: a graph node at the previous node's pose composed with the front end's motion,
// refined by ICP against the older active submap (local matching); a consecutive edge; an
// edge from each of the two active submaps. Every closure_search_travel of path the scan is
// searched (branch and bound, then ICP refinement) against the nearest finished submaps;
// accepted matches become Cauchy-loss closure edges, their covariance shaped by the ICP's
// normal equations and widened along a ridge of the score (registration/score_profile.hpp).
// Every optimize_every_closures closures a snapshot is solved in the background under
// graduated non-convexity of the closures' loss. finish() solves once more and deactivates
// what that solve flags as outliers.
//
// Determinism: every decision depends on the input only. Optimisation i is started at
// scan s_i on a snapshot of the graph and its result applied at scan s_i +
// optimize_latency_scans (add_scan blocks there only if the background solve is not done),
// so the same scans give the same bytes whether the solve ran on a thread or inline
// (BackendOptions::background = false runs it inline at s_i, for tests and offline runs).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::backend {

// Every length in metres, every angle in radians. validate() throws std::invalid_argument
// naming the first bad field.
struct BackendOptions {
  // --- grids ---
  double resolution = 0.05;  // submaps and the final map (Hess 2016: 5 cm)
  // Returns farther than this are cut to misses only, for submaps, matching and the map:
  // keeps a submap's grid (and its search pyramid) to a few MB whatever the lidar's range.
  double max_range = 15.0;

  // --- submaps (Hess 2016, section IV) ---
  // A new submap starts every submap_travel of path, where path counts rotation as
  // rotation_travel_radius metres per radian (turning on the spot changes what a lidar
  // sees as much as driving does); every scan goes into the two newest submaps, so a
  // submap covers ~2 x submap_travel and consecutive submaps overlap by half.
  double submap_travel = 3.0;
  double rotation_travel_radius = 1.0;

  // --- graph nodes ---
  // A scan gets a node of its own once the path since the last node reaches node_travel
  // (and where a submap starts or a closure is searched); the scans between hang rigidly
  // on the last node at their locally matched pose. Hess 2016's motion filter drops such
  // scans; here they still go into the submaps and get a pose, but the optimiser does not
  // carry them: on Intel (13 631 scans, robot often still or turning slowly) a tenth of
  // the nodes, and each solve a tenth of the work. 0: every scan is a node.
  double node_travel = 0.2;

  // --- local matching ---
  // Each scan is point-to-line ICP matched against the older active submap's points from
  // the front end's prediction (Censi 2008; sensornet_registration's icp). Off: the front
  // end's motion is taken as is. The correction is kept only if it stays within these
  // bounds, enough points found a correspondence and their RMS point-to-line distance is
  // within local_max_rms (a bad match falls back to the motion). A tenth, not most:
  // turning on the spot or into a new room, most of a scan sees what the submap has not
  // seen yet (FR079's last minutes: 290 scans in a row with 7-25 % of their points
  // matched at 1-3 cm RMS were refused at a quarter, the submaps were chained from wheel
  // odometry while turning, and that part of the map ended 2 m off).
  bool local_matching = true;
  double local_max_correction = 0.3;
  double local_max_rotation = 0.2;
  double local_min_inlier_fraction = 0.1;
  double local_max_rms = 0.05;
  // The input motion as the match's prior, with the sigma of the motion constraints
  // below: in directions the scan constrains less than that prior (a corridor's axis, a
  // room seen through a door) the pose stays where the motion put it (IcpOptions::
  // prior_information). Without it ICP slid along such directions, up to
  // local_max_correction, from predictions that were right (Intel's noisy log: 0.27 m while
  // turning on the spot, where odometry was 5 mm off). On the raw logs, over seven
  // node_travel runs: Intel 0.018-0.023 m (off: 0.018-0.043), FR079 0.031 in all (off: the
  // same); before local_icp's heading starts, FR079 failed with it (0.148-0.168 m), its
  // spins logged short (docs/benchmarks.md).
  bool local_motion_prior = true;
  // The share of a turn that wheel odometry may leave out (skid steering spinning on the
  // spot worst): a scan that turned by the motion's rotation r is also matched from the
  // headings within +-local_heading_slip x |r| of the prediction (and always from the two
  // neighbouring ICP basins; see local_icp in submap_backend.cpp), and its correction may
  // reach local_max_rotation + local_heading_slip x |r|. On the raw logs 3 and 6 give the
  // same paths; 0 (neighbouring basins only) fails FR079 in one of seven runs
  // (docs/benchmarks.md).
  double local_heading_slip = 3.0;
  // Where the input motion's 3 sigma (the motion_* model below) reaches past ICP's basin (its
  // correspondence floor), the prediction may lie in another wall's basin: a correlative
  // search (branch and bound, Olson 2009; Hess 2016's real-time scan matcher) over that
  // window on the submap's grid gives ICP a second start, kept if the scan lies better
  // there. Scans far apart with rough odometry (the noisy logs: 0.5-3 m) need it; a robot
  // logging every scan never reaches the window.
  bool local_search = true;

  // --- consecutive constraints ---
  // A scan matcher on a grid of `resolution` puts each point within +-resolution/2 of its
  // cell centre, sigma r / sqrt(12); over n points, of which 1 in points_per_independent
  // is taken as independent (neighbouring returns on one wall err together), the pose's
  // sigma is sigma_point / sqrt(n / points_per_independent), the heading's that over the
  // RMS point range. A motion is the difference of two such matches: variance x 2.
  double points_per_independent = 16.0;
  double min_translation_sigma = 0.005;  // floor of that model (a few hundred points)
  double min_rotation_sigma = 0.002;

  // --- motion constraints ---
  // The input motion between consecutive graph nodes is an edge too, with sigma (m and
  // rad alike) = motion_min_sigma + per_metre x distance + per_radian x rotation: a
  // deliberately loose model of wheel odometry (a few % of distance is typical; 10 % here)
  // that matters only where the scan matches leave a direction free.
  // On: these edges, and the local matches' edges shaped by their ICP like the closures'
  // (weak along a corridor). Off: isotropic local edges and no motion edges.
  bool motion_edges = false;
  double motion_min_sigma = 0.01;
  double motion_sigma_per_metre = 0.1;
  double motion_sigma_per_radian = 0.1;

  // --- loop closure (Hess 2016, section V) ---
  double closure_search_travel = 0.5;  // path between scans that are searched
  // Window half-widths around the graph's estimate: a base plus a growth per metre of
  // path since the last accepted closure (odometry-like drift), capped; at the cap the
  // robot counts as lost and the whole submap is searched in every heading.
  double window_xy_base = 1.0;
  double window_xy_per_metre = 0.05;
  double window_xy_max = 6.0;
  double window_theta_base = 0.35;
  double window_theta_per_metre = 0.02;
  double window_theta_max = 1.0;
  // Submaps whose centre is farther than this plus the window from the scan are skipped.
  double closure_reach = 6.0;
  // Submaps among the scan's newest ones, which its consecutive constraints already tie,
  // are not searched.
  std::size_t closure_exclude_recent_submaps = 2;
  // At most this many submaps (the nearest centres) are searched per scan: bounds the
  // search cost where the robot has passed many times.
  std::size_t closure_max_submaps_per_scan = 3;
  double closure_min_score = 0.6;  // mean likelihood (0..1) of the match
  // Ambiguity: rejected when a distinct second solution scores above this fraction of
  // the best (a corridor or a repeated room). Also what "cannot tell apart" means along a
  // closure's weakest direction: the stretch over which the score stays above this
  // fraction of the match's widens the closure's variance along it (a corridor).
  double closure_max_second_ratio = 0.9;
  // Cauchy scale (whitened sigmas) of closure edges: beyond it the optimiser flags the
  // edge as an outlier and it is deactivated (see outlier_strikes). 5, not 3: a closure's
  // sigma is a model, and true closures sit 3-5 sigmas off often enough that at 3 the
  // final solve found dropping whole groups of them cheaper than bending the chain (the
  // rooms-loop test without local matching; FR079: 0.80 m mean relation error at 3, 0.033
  // m at 5). A false closure metres away is thousands of sigmas off either way.
  double closure_loss_scale = 5.0;
  // A closure's variance is this factor squared times a consecutive match's (the search
  // lattice is the grid's; the scan is matched against a whole submap) plus the submap's
  // own (Submap::variance_xy/_theta: the mean variance of its scans' insertion poses, so a
  // submap built from unmatched front-end motions makes weaker closures).
  double closure_sigma_factor = 3.0;

  // --- optimisation (Konolige 2010 / Hess 2016 section V.B) ---
  // Graduated non-convexity (H. Yang, P. Antonante, V. Tzoumas, L. Carlone, "Graduated
  // non-convexity for robust spatial perception", RA-L 2020): each solve runs once per
  // factor, closures' Cauchy scale = closure_loss_scale x factor, each warm-started from
  // the last, the final factor 1. A true closure may arrive a hundred sigmas off a graph
  // that has drifted, where a plain Cauchy loss no longer feels it; at a wide scale the loss
  // is nearly quadratic and closes the loop, and the narrowing scales then let the
  // consistent closures hold the graph while a false one's pull fades.
  std::vector<double> gnc_scale_factors = {100.0, 20.0, 5.0, 1.0};
  // A closure flagged as an outlier by this many background solves in a row is
  // deactivated (0: only the final solve deactivates). 0 by default: on FR079 (raw
  // odometry, an earlier configuration) deactivating after 2 flags dropped true closures
  // that had met a graph not yet corrected, and the mean relation error went from 0.034 m
  // to 0.075 m; meanwhile the Cauchy weight keeps a false one from pulling.
  int outlier_strikes = 0;
  std::size_t optimize_every_closures = 4;  // accepted closures between optimisations
  // ... and at least this much path (submap_travel's measure) since the last one started:
  // a solve costs the whole graph, so solving at every few closures makes the total grow
  // with the square of the path (Intel: ~700 solves). Hess 2016 solves every 90 nodes.
  double optimize_every_travel = 0.0;
  std::size_t optimize_latency_scans = 20;  // scans between start and apply
  bool background = true;                   // false: solve inline (same results)
  int optimizer_iterations = 30;
  int final_optimizer_iterations = 100;
  // finish(): rounds of "solve, deactivate the closures it flags"; the solve after the
  // last round keeps what it flags, down-weighted by the loss (0: flag nothing off).
  int final_outlier_rounds = 3;

  // --- search cost ---
  double search_min_score = 0.45;  // the GlobalSearcher's own pruning floor
  // Each search's headings are split into search_partitions parts, searched on up to
  // search_threads threads. The result depends on the partitions (each prunes on its own
  // best), never on the threads: more threads than partitions are idle.
  int search_partitions = 1;
  int search_threads = 1;
  // Finished submaps' search pyramids kept in memory, MB (least recently searched dropped
  // first, then rebuilt from the submap's scans when a search needs them again: the
  // answer never depends on it, only memory and time). Intel's 281 pyramids: 146 MB.
  double search_cache_mb = 64.0;

  void validate() const;
};

struct FrontEndScan {
  Time stamp;
  // The robot's motion from the previous scan to this one (robot frame of the previous
  // scan), as the front end estimated it; for the first scan, its pose (the frame the
  // trajectory and the map are given in).
  Pose2D motion;
  std::vector<Point2D> ray_ends;  // robot frame
  std::vector<uint8_t> hit;       // per ray: ended on an obstacle
  Point2D lidar_origin;           // robot frame
};

struct BackendStats {
  std::size_t scans = 0;
  std::size_t submaps = 0;
  std::size_t nodes = 0;                   // scans with a graph node of their own
  std::size_t local_matches_used = 0;      // ICP corrections kept
  std::size_t local_heading_switches = 0;  // local matches won by another heading's start
  std::size_t map_renders = 0;     // map() / live_map() renderings of every scan from scratch
  std::size_t local_searches = 0;  // correlative searches of local matches (local_search)
  std::size_t local_search_switches = 0;  // local matches won by the search's start
  std::size_t closure_searches = 0;       // (scan, submap) searches run
  std::size_t closures_accepted = 0;      // edges added
  std::size_t closures_ambiguous = 0;     // rejected by the second-best check
  std::size_t closures_unrefined = 0;     // dropped: ICP did not settle near the match
  std::size_t closures_widened = 0;       // added, variance widened along a score ridge
  std::size_t closures_outliers = 0;      // deactivated after the optimiser flagged them
  std::size_t optimizations = 0;          // including the final one
  std::size_t optimizer_iterations = 0;   // solver iterations over all of them
  double optimization_seconds = 0.0;      // wall clock, reports only
  double search_seconds = 0.0;            // wall clock, reports only
  std::size_t searchers_rebuilt = 0;      // pyramids rebuilt after search_cache_mb dropped them
  std::size_t searcher_bytes_peak = 0;    // most pyramid bytes held at once
};

class SubmapBackend {
 public:
  // Throws std::invalid_argument if options.validate() does.
  explicit SubmapBackend(const BackendOptions& options);
  ~SubmapBackend();
  SubmapBackend(const SubmapBackend&) = delete;
  SubmapBackend& operator=(const SubmapBackend&) = delete;

  // Throws std::invalid_argument if hit.size() != ray_ends.size() or after finish().
  void add_scan(const FrontEndScan& scan);
  // A loop closure from outside (place recognition, a test's forced false match): the
  // scan's pose in the submap's frame, added like a found one (Cauchy loss, closure
  // information), so the optimiser may reject it. Throws std::out_of_range for an unknown
  // scan or submap index (0-based, in order of addition).
  void add_closure(std::size_t scan, std::size_t submap, const Pose2D& submap_T_scan);
  // Joins the background work, finishes the open submaps, searches nothing more and runs
  // the final optimisation. Idempotent.
  void finish();

  // Optimised pose of every scan so far (the graph's current estimate before finish()).
  std::vector<TimedPose2D> trajectory() const;
  // The latest scan's pose (identity before the first): the live node asks at every scan.
  Pose2D latest_pose() const;
  std::size_t scans() const;
  // Every scan re-inserted at its pose: resolution cells, -1 unknown, 0..100, frame "map".
  // Kept between calls: while no optimisation has moved the graph, only the scans added
  // since are inserted (same bytes as rendering them all). Not for concurrent calls.
  OccupancyGrid map() const;
  // map() for a running node to publish: after a solve that moved the graph the whole map
  // is rendered again only once the scans since the last whole rendering reach a tenth of
  // all of them (the scans between go in at their current poses), so rendering costs stay
  // linear in the scans, not in scans x solves (a simulated Intel demo: 56 solves, 34 of
  // 46 s in rendering). Shares map()'s kept rendering.
  OccupancyGrid live_map() const;
  BackendStats stats() const;
  const BackendOptions& options() const;

  // --- for map joining: fusion's joint graph puts the fixed sensors into this graph ---
  // The pose graph as it stands (a copy): scan nodes (kind kScanNode; the first one fixed,
  // the gauge) and submap nodes (kSubmapNode, a submap's frame), with every edge.
  pose_graph::PoseGraph graph() const;
  static constexpr pose_graph::NodeKind kScanNode = 1;
  static constexpr pose_graph::NodeKind kSubmapNode = 2;
  // Submaps in order of creation; the finished ones come first and never change in their
  // own frame again.
  std::size_t submap_count() const;
  std::size_t finished_submap_count() const;
  pose_graph::NodeId submap_node(std::size_t submap) const;
  // A finished submap's grid in its own frame (resolution cells, -1 unknown, 0..100), built
  // from its scans as its search grid is. Throws std::out_of_range for a submap that is not
  // finished.
  OccupancyGrid submap_grid(std::size_t submap) const;
  // trajectory() and map() with the graph's nodes at `node_poses` (by NodeId, e.g. an
  // optimisation's result over graph() with more nodes added): the scans between nodes
  // keep their offsets. Throws std::invalid_argument if node_poses has fewer entries than
  // the graph has nodes.
  std::vector<TimedPose2D> trajectory(const std::vector<Pose2D>& node_poses) const;
  OccupancyGrid map(const std::vector<Pose2D>& node_poses) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensornet::backend

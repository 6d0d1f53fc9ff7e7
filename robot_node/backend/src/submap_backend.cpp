// SubmapBackend: the graph bookkeeping of Hess et al. 2016 (scan and submap nodes,
// consecutive, intra-submap and loop-closure edges), the local ICP matching, the closure
// search and the optimisation schedule (see the header for determinism).
#include "sensornet/backend/submap_backend.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <optional>
#include <stdexcept>
#include <utility>

#include <Eigen/Eigenvalues>

#include "scan_grid.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/mapping/log_odds_grid.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"
#include "sensornet/pose_graph/robust_solve.hpp"
#include "sensornet/registration/global_search.hpp"
#include "sensornet/registration/icp.hpp"
#include "sensornet/registration/match_covariance.hpp"
#include "sensornet/registration/score_profile.hpp"
#include "submap.hpp"

namespace sensornet::backend {
namespace {

using pose_graph::EdgeId;
using pose_graph::NodeId;

constexpr pose_graph::NodeKind kScanNode = SubmapBackend::kScanNode;
constexpr pose_graph::NodeKind kSubmapNode = SubmapBackend::kSubmapNode;

// Variances (x/y, theta) of one scan match, the model of BackendOptions
// (points_per_independent), the sigmas multiplied by `factor`.
struct Variance {
  double xy = 0.0;
  double theta = 0.0;
};
Variance match_variance(const BackendOptions& o, const std::vector<Point2D>& points,
                        double factor) {
  const double sigma_point = o.resolution / std::sqrt(12.0);
  const double independent =
      std::max(1.0, static_cast<double>(points.size()) / o.points_per_independent);
  const double sigma_xy = std::max(o.min_translation_sigma, sigma_point / std::sqrt(independent));
  const double sigma_theta = std::max(o.min_rotation_sigma, sigma_xy / rms_range(points));
  return {sigma_xy * sigma_xy * factor * factor, sigma_theta * sigma_theta * factor * factor};
}

// The variance of one point's residual in a match: the grid's sigma_point^2 over the
// 1 in points_per_independent that counts (match_variance's model, per point).
double point_residual_variance(const BackendOptions& o) {
  const double sigma_point = o.resolution / std::sqrt(12.0);
  return sigma_point * sigma_point * o.points_per_independent;
}

Eigen::Matrix3d information(const Variance& v) {
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  info(0, 0) = info(1, 1) = 1.0 / v.xy;
  info(2, 2) = 1.0 / v.theta;
  return info;
}

// The information of a full covariance, symmetrised against rounding.
Eigen::Matrix3d information(const Eigen::Matrix3d& covariance) {
  const Eigen::Matrix3d info = covariance.inverse();
  return 0.5 * (info + info.transpose());
}

double travel_of(const Pose2D& motion, double radius) {
  return std::hypot(motion.x, motion.y) + radius * std::abs(motion.theta);
}

registration::IcpOptions icp_options(const BackendOptions& o) {
  registration::IcpOptions icp;
  icp.max_correspondence_distance = std::max(0.5, 2.0 * o.local_max_correction);
  icp.min_correspondence_distance = std::max(0.1, 2.0 * o.resolution);
  icp.max_iterations = 30;
  return icp;
}

// The whole map's rendering grid grows in blocks of this many cells (12.8 m at 5 cm): a
// kept rendering is redone only when the path leaves its blocks or a solve moves the graph
// (block_geometry_for), not each time the box grows a cell, which into new ground is at
// nearly every map a live node publishes.
constexpr int kRenderBlock = 256;
// live_map() renders a moved graph again after at least this many new scans (and a tenth).
constexpr std::size_t kMinRerenderScans = 50;

// Where a closure's score cannot tell poses apart: along `direction` (unit), over
// +-extent metres from the match (see search_closures).
struct Ridge {
  Point2D direction{1.0, 0.0};
  double extent = 0.0;
};

}  // namespace

struct SubmapBackend::Impl {
  struct Pending {
    std::size_t apply_at = 0;  // scan index at which the result is applied
    std::future<pose_graph::OptimizeResult> future;
  };

  BackendOptions options;
  registration::IcpOptions icp;
  pose_graph::PoseGraph graph;
  std::vector<FrontEndScan> scans;
  // Per scan: the graph node it hangs on (its own, for a node scan, else the latest node
  // scan's) and its pose relative to that node.
  std::vector<NodeId> scan_nodes;
  std::vector<Pose2D> scan_offsets;
  std::vector<std::unique_ptr<Submap>> submaps;
  std::vector<EdgeId> closure_edges;
  std::vector<int> closure_strikes;  // consecutive optimisations flagging the edge
  BackendStats stats;
  double travel = 0.0;
  double last_node_travel = 0.0;
  double last_optimization_travel = 0.0;
  EdgeId edges_at_last_solve = 0;  // edges the previous background solve saw
  double last_search_travel = -1e300;
  double last_closure_travel = 0.0;
  std::size_t closures_since_optimization = 0;
  std::optional<Pending> pending;
  std::size_t searcher_bytes = 0;          // pyramids of the finished submaps held now
  uint64_t search_clock = 0;               // orders the searchers' uses, for dropping the oldest
  registration::IcpResult last_local_icp;  // of the latest scan's local match, if it had one
  double heading_carry = 0.0;  // heading correction of the latest scan's local match (0: none)
  Pose2D motion_since_node;    // the input motions since the latest node scan
  bool finished = false;
  // map()'s last rendering: scans [0, scans) at their poses after `optimizations` applied
  // solves, in the blocks their rays needed (block_geometry_for). While no solve moves the
  // nodes and the new scans' rays fit the same blocks, the next map() only inserts the new scans:
  // the same cells in the same order as rendering all of them, so the same bytes. A
  // simulated Intel run renders at every registration round, and from scratch that grew
  // with the square of the path.
  struct MapCache {
    std::optional<mapping::LogOddsGrid> grid;
    Box box;
    std::size_t scans = 0;
    std::size_t optimizations = 0;
    std::size_t whole_scans = 0;  // scans at the last rendering from scratch
  };
  MapCache map_cache;
  OccupancyGrid render(bool defer_solves);

  explicit Impl(const BackendOptions& o) : options(o), icp(icp_options(o)) {}

  Pose2D pose_of(std::size_t scan) const {
    return geometry::compose(graph.pose(scan_nodes[scan]), scan_offsets[scan]);
  }

  std::vector<Submap*> active() {
    std::vector<Submap*> a;
    for (auto& s : submaps) {
      if (!s->finished) a.push_back(s.get());
    }
    return a;
  }

  // The sigma (m and rad alike) of an input motion: the model of BackendOptions' motion
  // constraints.
  double motion_sigma(const Pose2D& m) const {
    return options.motion_min_sigma + options.motion_sigma_per_metre * std::hypot(m.x, m.y) +
           options.motion_sigma_per_radian * std::abs(m.theta);
  }

  // ICP's options for a local match after `motion`: the motion's prior, in the units of the
  // normal equations (one residual's variance, match_variance's point model, over the
  // motion's variance).
  registration::IcpOptions local_icp_options(const Pose2D& motion) const {
    registration::IcpOptions o = icp;
    if (!options.local_motion_prior) return o;
    const double s = motion_sigma(motion);
    o.prior_information[0] = o.prior_information[4] = o.prior_information[8] =
        point_residual_variance(options) / (s * s);
    return o;
  }

  // ICP of a scan against an active submap from `initial`, the prediction after `motion`.
  // Spinning on the spot, wheel odometry can log a fraction of the turn (skid steering
  // most of all: the wheels slip sideways; FR079's spins are logged at 1/2 to 1/10), and
  // one ICP from such a heading converges in the basin of the wrong wall: FR079's scan
  // 4634, 5 deg short, landed 9 deg the other way and bent the rest of the log. So more
  // headings, a basin apart (the rotation that moves the scan's RMS return by ICP's
  // correspondence floor), are scored at the predicted position (the likelihood of
  // IcpTarget: Olson 2009's correlative search, over the heading only):
  // - within +-local_heading_slip x the logged rotation;
  // - out to `carry`, the previous scan's heading correction: slip lasts through a spin,
  //   so the last correction predicts the next, as a pose extrapolator that trusts the
  //   matched motion over the odometry does (Hess 2016); FR079's scan 4649 logged 1 deg of
  //   an 11 deg turn, the scan before it 1 deg of 5;
  // - at least the two neighbouring basins (FR079's scan 4538 logged 0.8 deg of 4).
  // If one scores above the prediction, ICP runs from it too, and its answer wins if it
  // is another one and the scan lies better there. With local_search, where the motion's
  // 3 sigma reaches past ICP's basin, the best pose of a branch-and-bound search over that
  // window on the submap's grid is one more start, by the same rule (the noisy logs' scans,
  // 0.5-3 m apart: Örebro 0.58 -> 0.20 m).
  registration::IcpResult local_icp(const std::vector<Point2D>& points, const Submap& submap,
                                    const Pose2D& initial, const Pose2D& motion, double carry) {
    const registration::IcpTarget& target = *submap.target;
    const registration::IcpOptions o = local_icp_options(motion);
    registration::IcpResult best = registration::icp_point_to_line(points, target, initial, o);
    const double step = o.min_correspondence_distance / rms_range(points);
    const double sigma = options.resolution;
    double best_score = -1.0;  // the likelihood at best.pose, once needed
    // ICP from `start` too; its answer replaces the best if it is another basin (not within
    // half a heading step and two cells: taking a last-bit better score would make the
    // result depend on each run's rounding) and the scan lies better there.
    auto try_start = [&](const Pose2D& start) {
      const registration::IcpResult other =
          registration::icp_point_to_line(points, target, start, o);
      const Pose2D d = geometry::between(best.pose, other.pose);
      if (std::abs(d.theta) <= 0.5 * step && std::hypot(d.x, d.y) <= 2.0 * options.resolution)
        return false;
      if (best_score < 0.0) best_score = target.likelihood(points, best.pose, sigma);
      const double score = target.likelihood(points, other.pose, sigma);
      if (score <= best_score) return false;
      best = other;
      best_score = score;
      return true;
    };
    const double window = options.local_heading_slip * std::abs(motion.theta);
    const int low =
        std::min(-1, static_cast<int>(std::floor((std::min(0.0, carry) - window) / step)));
    const int high =
        std::max(1, static_cast<int>(std::ceil((std::max(0.0, carry) + window) / step)));
    Pose2D start = initial;
    double start_score = target.likelihood(points, initial, sigma);
    for (int k = low; k <= high; ++k) {
      if (k == 0) continue;
      Pose2D p = initial;
      p.theta += k * step;
      const double score = target.likelihood(points, p, sigma);
      if (score > start_score) {
        start_score = score;
        start = p;
      }
    }
    if (start.theta != initial.theta && try_start(start)) ++stats.local_heading_switches;
    const double reach = 3.0 * motion_sigma(motion);
    if (options.local_search && reach > o.min_correspondence_distance) {
      registration::GlobalSearchOptions so;
      so.min_score = 0.05;  // any place at all: the likelihood against the best decides
      so.threads = 1;
      so.partitions = 1;
      const registration::GlobalSearcher searcher(submap.grid(scans, options).to_occupancy_grid(),
                                                  so);
      registration::SearchWindow w;
      w.center = initial;
      w.x_half = w.y_half = reach;
      w.theta_half = std::min(reach, M_PI);
      ++stats.local_searches;
      const registration::GlobalSearchResult found = searcher.search(points, w);
      if (found.found && try_start(found.pose)) ++stats.local_search_switches;
    }
    return best;
  }

  // The front end's prediction (after `motion`) refined against the older active submap;
  // nullopt when the match is not trusted.
  std::optional<Pose2D> local_match(const Pose2D& predicted, const Pose2D& motion,
                                    const std::vector<Point2D>& points, const Submap*& matched) {
    matched = nullptr;
    const std::vector<Submap*> a = active();
    const double carry = heading_carry;
    heading_carry = 0.0;
    if (!options.local_matching || a.empty() || points.size() < 10) return std::nullopt;
    const Submap& target = *a.front();
    if (target.points.size() < 20) return std::nullopt;
    const Pose2D origin = graph.pose(target.node);
    const Pose2D initial = geometry::between(origin, predicted);
    const registration::IcpResult r = local_icp(points, target, initial, motion, carry);
    const Pose2D d = geometry::between(initial, r.pose);
    // Not `converged`: ICP often stops at its iteration cap a tenth of a millimetre from
    // the answer; the residual says whether the match is good.
    if (r.rms_error > options.local_max_rms ||
        static_cast<double>(r.inliers) <
            options.local_min_inlier_fraction * static_cast<double>(points.size()) ||
        std::hypot(d.x, d.y) > options.local_max_correction ||
        std::abs(d.theta) >
            options.local_max_rotation + options.local_heading_slip * std::abs(motion.theta)) {
      return std::nullopt;
    }
    matched = &target;
    last_local_icp = r;
    heading_carry = d.theta;
    return geometry::compose(origin, r.pose);
  }

  bool submap_due() const {
    return submaps.empty() || travel - submaps.back()->start_travel >= options.submap_travel;
  }

  bool search_due() const { return travel - last_search_travel >= options.closure_search_travel; }

  // Called at node scans only: a submap's frame is a node scan's pose.
  void add_submap_if_due(std::size_t index) {
    if (!submap_due()) return;
    std::vector<Submap*> a = active();
    if (a.size() >= 2) {
      a.front()->finish(scans, options);
      hold_searcher(*a.front());
    }
    auto s = std::make_unique<Submap>();
    s->node = graph.add_node(graph.pose(scan_nodes[index]), kSubmapNode);
    if (options.local_matching) {
      s->target = std::make_unique<registration::IcpTarget>(std::vector<Point2D>{}, icp);
    }
    s->start_travel = travel;
    submaps.push_back(std::move(s));
    ++stats.submaps;
  }

  // Every scan's returns go into the active submaps; node scans also get an edge from each.
  // `matched`: the submap the scan was ICP-matched against, if any. That edge carries one
  // match's information. Without a match the edges only restate the chain of motions since
  // the submap's first scan, so they get that chain's: n consecutive motions, variance
  // 2 n sigma^2.
  void insert_into_active(std::size_t index, const std::vector<Point2D>& points,
                          const Submap* matched, bool node_scan) {
    const Pose2D pose = pose_of(index);
    for (Submap* s : active()) {
      const double steps = static_cast<double>(std::max<std::size_t>(1, s->scans.size()));
      // Matched against the other active submap: both hold the scans since this one
      // began, so the pose relative to this one is two matches apart.
      const double factor = s == matched         ? 1.0
                            : matched != nullptr ? std::sqrt(2.0)
                                                 : std::sqrt(2.0 * steps);
      const Variance v = match_variance(options, points, factor);
      const Pose2D rel = geometry::between(graph.pose(s->node), pose);
      if (node_scan) {
        graph.add_edge(s->node, scan_nodes[index], rel,
                       match_information(v, matched != nullptr, factor));
      }
      s->insert(index, rel, points, options.resolution, v.xy, v.theta);
    }
  }

  // `refined`: the ICP that refined the match, if it did; its normal equations shape the
  // closure's covariance (below). `ridge`: the variance along it is at least that of a
  // uniform spread over the ridge (extent^2 / 3).
  void add_closure_edge(std::size_t scan, const Submap& submap, const Pose2D& measured,
                        const std::vector<Point2D>& points,
                        const registration::IcpResult* refined = nullptr, const Ridge& ridge = {}) {
    // The match's own variance plus the submap's: a closure against a submap whose scans
    // were chained by the front end's motions alone is only as good as that chain.
    Variance v = match_variance(options, points, options.closure_sigma_factor);
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    covariance(0, 0) = covariance(1, 1) = v.xy;
    covariance(2, 2) = v.theta;
    if (refined != nullptr) {
      if (const auto shaped = shaped_covariance(*refined, options.closure_sigma_factor)) {
        covariance = *shaped;
      }
    }
    const Eigen::Vector2d u(ridge.direction.x, ridge.direction.y);
    const double along = u.dot(covariance.topLeftCorner<2, 2>() * u);
    const double spread = ridge.extent * ridge.extent / 3.0;
    if (spread > along) {
      covariance.topLeftCorner<2, 2>() += (spread - along) * u * u.transpose();
      ++stats.closures_widened;
    }
    covariance(0, 0) += submap.variance_xy;
    covariance(1, 1) += submap.variance_xy;
    covariance(2, 2) += submap.variance_theta;
    // A scan without a node of its own: the edge goes to its node, through its offset.
    const Pose2D to_node = geometry::compose(measured, geometry::inverse(scan_offsets[scan]));
    const EdgeId e = graph.add_edge(submap.node, scan_nodes[scan], to_node, information(covariance),
                                    pose_graph::Loss::cauchy(options.closure_loss_scale));
    closure_edges.push_back(e);
    closure_strikes.push_back(0);
    ++stats.closures_accepted;
    ++closures_since_optimization;
  }

  // The information of a local match's edge: shaped by its ICP (shaped_covariance, with
  // `factor`) when the scan was matched, else the isotropic model `v`.
  Eigen::Matrix3d match_information(const Variance& v, bool matched, double factor) const {
    if (matched && options.motion_edges) {
      if (const auto shaped = shaped_covariance(last_local_icp, factor))
        return information(*shaped);
    }
    return information(v);
  }

  // The input motion (wheel odometry, or the front end's) between two consecutive node
  // scans as an edge of its own, with a noise that grows with the motion. Where the scan
  // matches constrain the pose it is negligible beside them; where they do not (along a
  // corridor, whose matches now say so, see shaped_covariance) it is what holds the chain,
  // as the odometry constraints of Hess 2016's optimisation problem do.
  void add_motion_edge(NodeId from, NodeId to) {
    const Pose2D& m = motion_since_node;
    const double sxy = motion_sigma(m);
    // The same terms as sxy, summed in another order. Kept: with one sum (a last-bit
    // change) Intel with motion edges scores 0.22 m instead of the 0.0185 m of
    // docs/benchmarks.md, which shows how far that figure is from a property of the method.
    const double st = options.motion_min_sigma +
                      options.motion_sigma_per_radian * std::abs(m.theta) +
                      options.motion_sigma_per_metre * std::hypot(m.x, m.y);
    graph.add_edge(from, to, m, information(Variance{sxy * sxy, st * st}));
  }

  // A match's covariance in the shape of its point-to-line normal equations J^T W J, scaled
  // to the point model of match_variance (each independent return with the grid's
  // variance, the closure factor on top): a corridor constrains the pose across its axis
  // and barely along it, and an isotropic covariance would let a closure that slid along it
  // pull the graph with full weight (FR079's long corridor: segments 0.8 m off). An
  // unconstrained direction gets the window's variance: the search bounded it, no more.
  // Censi 2007 ("An accurate closed-form estimate of ICP's covariance") for the shape;
  // nullopt when the ICP has no usable normal equations.
  std::optional<Eigen::Matrix3d> shaped_covariance(const registration::IcpResult& r,
                                                   double factor) const {
    registration::MatchCovarianceModel m;
    m.point_variance = point_residual_variance(options) * factor * factor;
    m.max_translation_variance = options.window_xy_max * options.window_xy_max;
    m.floor_translation_variance = options.min_translation_sigma * options.min_translation_sigma;
    m.floor_rotation_variance = options.min_rotation_sigma * options.min_rotation_sigma;
    const auto c = registration::shaped_covariance(r.normal_matrix, m);
    if (!c) return std::nullopt;
    return Eigen::Matrix3d(
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(c->data()));
  }

  // A finished submap's searcher, rebuilt if search_cache_mb dropped it; valid until the
  // next call (which may drop it).
  const registration::GlobalSearcher& searcher_of(Submap& s) {
    if (!s.searcher) {
      s.build_searcher(scans, options);
      ++stats.searchers_rebuilt;
    } else {
      searcher_bytes -= s.searcher->memory_bytes();
    }
    hold_searcher(s);
    return *s.searcher;
  }

  // Counts s's searcher as held and most recently used, then drops the least recently used
  // others while the pyramids exceed search_cache_mb.
  void hold_searcher(Submap& s) {
    s.last_search = ++search_clock;
    searcher_bytes += s.searcher->memory_bytes();
    stats.searcher_bytes_peak = std::max(stats.searcher_bytes_peak, searcher_bytes);
    const auto budget = static_cast<std::size_t>(options.search_cache_mb * 1024.0 * 1024.0);
    while (searcher_bytes > budget) {
      Submap* oldest = nullptr;
      for (const auto& other : submaps) {
        if (other.get() != &s && other->searcher &&
            (oldest == nullptr || other->last_search < oldest->last_search)) {
          oldest = other.get();
        }
      }
      if (oldest == nullptr) break;
      searcher_bytes -= oldest->searcher->memory_bytes();
      oldest->searcher.reset();
    }
  }

  void search_closures(std::size_t index, const std::vector<Point2D>& points) {
    last_search_travel = travel;
    if (points.size() < 10) return;
    const double since = travel - last_closure_travel;
    const double xy = std::min(options.window_xy_max,
                               options.window_xy_base + options.window_xy_per_metre * since);
    // At the cap the drift is no longer bounded by the model: lost, every heading.
    const bool lost = xy >= options.window_xy_max;
    const double theta =
        lost ? M_PI
             : std::min(options.window_theta_max,
                        options.window_theta_base + options.window_theta_per_metre * since);
    const Pose2D pose = pose_of(index);
    const std::size_t active_count = active().size();
    const std::size_t searchable =
        submaps.size() > active_count + options.closure_exclude_recent_submaps
            ? submaps.size() - active_count - options.closure_exclude_recent_submaps
            : 0;
    std::vector<std::pair<double, std::size_t>> candidates;
    for (std::size_t j = 0; j < searchable; ++j) {
      const Point2D c = geometry::transform(graph.pose(submaps[j]->node), submaps[j]->center);
      const double d = std::hypot(c.x - pose.x, c.y - pose.y);
      if (d <= options.closure_reach + xy) candidates.emplace_back(d, j);
    }
    std::sort(candidates.begin(), candidates.end());
    if (candidates.size() > options.closure_max_submaps_per_scan) {
      candidates.resize(options.closure_max_submaps_per_scan);
    }
    for (const auto& [distance, j] : candidates) {
      Submap& s = *submaps[j];
      const registration::GlobalSearcher& searcher = searcher_of(s);
      registration::SearchWindow window;
      window.center = geometry::between(graph.pose(s.node), pose);
      window.x_half = window.y_half = xy;
      window.theta_half = theta;
      const registration::GlobalSearchResult r = searcher.search(points, window);
      ++stats.closure_searches;
      stats.search_seconds += r.stats.seconds;
      if (!r.found || r.score < options.closure_min_score) continue;
      if (r.has_second && r.second_score > options.closure_max_second_ratio * r.score) {
        ++stats.closures_ambiguous;
        continue;
      }
      // The lattice answer refined off the lattice against the submap's points. A match
      // whose refinement does not converge within a search cell of it is dropped: ICP
      // slid (along a corridor, to the next door of a row) or found no stable pose, so the
      // lattice answer is one point of a ridge, and as an edge it would pin the scan there
      // with full weight in every direction. On Intel such closures (12 % of those found)
      // slid a corridor 2.2 m (mean relation error 0.18 m against 0.059 m without them).
      const registration::IcpResult refined =
          registration::icp_point_to_line(points, s.points, r.pose, icp);
      const Pose2D d = geometry::between(r.pose, refined.pose);
      if (!refined.converged || std::hypot(d.x, d.y) > 2.0 * options.resolution ||
          std::abs(d.theta) > 0.05) {
        ++stats.closures_unrefined;
        continue;
      }
      // Along the direction the refinement's normal equations constrain least, the score
      // itself says how far the match pins the scan: in a corridor whose walls carry the
      // match it stays within closure_max_second_ratio of the best over metres, and the
      // normal equations, fed by the tilt of normals fitted to rasterised walls, claim a
      // precision there that the score does not have. On Intel such closures slid ~1 m
      // along the corridor from the truth, alternating with right ones of the same score.
      Ridge ridge;
      ridge.direction = registration::weakest_translation(refined.normal_matrix);
      ridge.extent = registration::ambiguous_extent(
          registration::score_profile(searcher.fine(), points, refined.pose, ridge.direction, xy),
          options.closure_max_second_ratio);
      add_closure_edge(index, s, refined.pose, points, &refined, ridge);
      last_closure_travel = travel;
    }
  }

  void start_optimization(std::size_t index, int iterations) {
    Pending p;
    p.apply_at = index + options.optimize_latency_scans;
    auto solve = [snapshot = graph, factors = options.gnc_scale_factors, iterations,
                  first_new = edges_at_last_solve] {
      return pose_graph::robust_solve(snapshot, factors, iterations, first_new);
    };
    edges_at_last_solve = static_cast<EdgeId>(graph.edges());
    p.future = std::async(options.background ? std::launch::async : std::launch::deferred,
                          std::move(solve));
    if (!options.background) p.future.wait();  // deferred: runs now, inline
    pending = std::move(p);
    closures_since_optimization = 0;
  }

  // Applies a result; closures it flags (chi2 beyond the Cauchy scale) for `strikes`
  // optimisations in a row are deactivated. Returns how many were.
  std::size_t apply(const pose_graph::OptimizeResult& result, int strikes) {
    graph.apply(result);
    ++stats.optimizations;
    stats.optimization_seconds += result.summary.seconds;
    stats.optimizer_iterations += static_cast<std::size_t>(result.summary.iterations);
    std::size_t dropped = 0;
    for (std::size_t k = 0; k < closure_edges.size(); ++k) {
      const EdgeId e = closure_edges[k];
      if (e >= result.edges.size() || !graph.edge(e).active) continue;
      closure_strikes[k] = result.edges[e].outlier ? closure_strikes[k] + 1 : 0;
      if (strikes > 0 && closure_strikes[k] >= strikes) {
        graph.set_edge_active(e, false);
        ++stats.closures_outliers;
        ++dropped;
      }
    }
    return dropped;
  }

  void finish_pending() {
    if (!pending) return;
    const pose_graph::OptimizeResult result = pending->future.get();
    pending.reset();
    apply(result, options.outlier_strikes);
  }

  void add_scan(const FrontEndScan& scan) {
    if (finished) throw std::invalid_argument("SubmapBackend::add_scan after finish()");
    if (scan.hit.size() != scan.ray_ends.size()) {
      throw std::invalid_argument("FrontEndScan: hit and ray_ends differ in size");
    }
    const std::size_t index = scans.size();
    scans.push_back(scan);
    const std::vector<Point2D> points = hit_points(scan, options.max_range);
    const Submap* matched = nullptr;
    bool node_scan = true;
    if (index == 0) {
      // The first scan's motion is its pose: the caller's frame (robot_node: the odometry
      // frame at the first scan, where the front end starts too).
      scan_nodes.push_back(graph.add_node(scan.motion, kScanNode, true));
      scan_offsets.push_back({});
      ++stats.nodes;
    } else {
      const Pose2D previous = pose_of(index - 1);
      const Pose2D predicted = geometry::compose(previous, scan.motion);
      motion_since_node = geometry::compose(motion_since_node, scan.motion);
      Pose2D pose = predicted;
      if (const auto refined = local_match(predicted, scan.motion, points, matched)) {
        pose = *refined;
        ++stats.local_matches_used;
      }
      travel += travel_of(geometry::between(previous, pose), options.rotation_travel_radius);
      const NodeId last = scan_nodes.back();
      node_scan = travel - last_node_travel >= options.node_travel || submap_due() || search_due();
      if (node_scan) {
        last_node_travel = travel;
        scan_nodes.push_back(graph.add_node(pose, kScanNode));
        scan_offsets.push_back({});
        graph.add_edge(last, scan_nodes.back(), geometry::between(graph.pose(last), pose),
                       match_information(match_variance(options, points, std::sqrt(2.0)),
                                         matched != nullptr, std::sqrt(2.0)));
        if (options.motion_edges) add_motion_edge(last, scan_nodes.back());
        motion_since_node = {};
        ++stats.nodes;
      } else {
        scan_nodes.push_back(last);
        scan_offsets.push_back(geometry::between(graph.pose(last), pose));
      }
    }
    ++stats.scans;
    if (node_scan) add_submap_if_due(index);
    insert_into_active(index, points, matched, node_scan);
    if (node_scan && search_due()) search_closures(index, points);
    if (pending && index >= pending->apply_at) finish_pending();
    if (!pending && closures_since_optimization >= options.optimize_every_closures &&
        travel - last_optimization_travel >= options.optimize_every_travel) {
      last_optimization_travel = travel;
      start_optimization(index, options.optimizer_iterations);
    }
  }

  void finish() {
    if (finished) return;
    finished = true;
    finish_pending();
    for (Submap* s : active()) s->finish(scans, options);
    if (scans.empty()) return;
    // Outliers of the final solve are dropped and the graph solved again without them
    // (each round drops at least one edge, or ends).
    for (int round = 0;; ++round) {
      const int strikes = round < options.final_outlier_rounds ? 1 : 0;
      const pose_graph::OptimizeResult result = pose_graph::robust_solve(
          graph, options.gnc_scale_factors, options.final_optimizer_iterations);
      if (apply(result, strikes) == 0) break;
    }
  }
};

SubmapBackend::SubmapBackend(const BackendOptions& options) {
  options.validate();
  impl_ = std::make_unique<Impl>(options);
}

SubmapBackend::~SubmapBackend() {
  if (impl_->pending) impl_->pending->future.wait();
}

void SubmapBackend::add_scan(const FrontEndScan& scan) { impl_->add_scan(scan); }

void SubmapBackend::add_closure(std::size_t scan, std::size_t submap, const Pose2D& submap_T_scan) {
  if (scan >= impl_->scans.size()) throw std::out_of_range("SubmapBackend::add_closure: scan");
  if (submap >= impl_->submaps.size()) {
    throw std::out_of_range("SubmapBackend::add_closure: submap");
  }
  impl_->add_closure_edge(scan, *impl_->submaps[submap], submap_T_scan,
                          hit_points(impl_->scans[scan], impl_->options.max_range));
}

void SubmapBackend::finish() { impl_->finish(); }

std::vector<TimedPose2D> SubmapBackend::trajectory() const {
  return trajectory(impl_->graph.poses());
}

std::vector<TimedPose2D> SubmapBackend::trajectory(const std::vector<Pose2D>& node_poses) const {
  if (node_poses.size() < impl_->graph.nodes()) {
    throw std::invalid_argument("SubmapBackend::trajectory: fewer node poses than graph nodes");
  }
  std::vector<TimedPose2D> t;
  t.reserve(impl_->scans.size());
  for (std::size_t i = 0; i < impl_->scans.size(); ++i) {
    t.push_back({impl_->scans[i].stamp,
                 geometry::compose(node_poses[impl_->scan_nodes[i]], impl_->scan_offsets[i])});
  }
  return t;
}

Pose2D SubmapBackend::latest_pose() const {
  return impl_->scan_nodes.empty() ? Pose2D{} : impl_->pose_of(impl_->scan_nodes.size() - 1);
}

std::size_t SubmapBackend::scans() const { return impl_->scans.size(); }

OccupancyGrid SubmapBackend::map() const { return impl_->render(false); }

OccupancyGrid SubmapBackend::live_map() const { return impl_->render(true); }

OccupancyGrid SubmapBackend::Impl::render(bool defer_solves) {
  Impl& m = *this;
  Impl::MapCache& cache = m.map_cache;
  const double range = m.options.max_range;
  const std::size_t n = m.scans.size();
  const double res = m.options.resolution;
  const bool solved = cache.optimizations != m.stats.optimizations;
  const bool deferred =
      defer_solves && n - cache.whole_scans < std::max<std::size_t>(kMinRerenderScans, n / 10);
  bool extend = cache.grid && cache.scans <= n && (!solved || deferred);
  if (extend) {
    Box box = cache.box;
    for (std::size_t i = cache.scans; i < n; ++i) add_rays(box, m.scans[i], m.pose_of(i), range);
    extend = block_geometry_for(box, res, kRenderBlock) == cache.grid->geometry();
    if (extend) cache.box = box;
  }
  if (!extend) {
    cache = {};
    for (std::size_t i = 0; i < n; ++i) add_rays(cache.box, m.scans[i], m.pose_of(i), range);
    cache.grid.emplace(block_geometry_for(cache.box, res, kRenderBlock));
    cache.optimizations = m.stats.optimizations;
    cache.whole_scans = n;
    ++m.stats.map_renders;
  }
  for (std::size_t i = cache.scans; i < n; ++i) {
    insert_rays(*cache.grid, m.scans[i], m.pose_of(i), range);
  }
  cache.scans = n;
  OccupancyGrid map = crop(cache.grid->to_occupancy_grid(), geometry_for(cache.box, res));
  map.header.frame_id = "map";
  if (n > 0) map.header.stamp = m.scans.back().stamp;
  return map;
}

OccupancyGrid SubmapBackend::map(const std::vector<Pose2D>& node_poses) const {
  const std::vector<TimedPose2D> path = trajectory(node_poses);
  const double range = impl_->options.max_range;
  Box box;
  for (std::size_t i = 0; i < impl_->scans.size(); ++i) {
    add_rays(box, impl_->scans[i], path[i].pose, range);
  }
  const double res = impl_->options.resolution;
  mapping::LogOddsGrid grid(block_geometry_for(box, res, kRenderBlock));
  for (std::size_t i = 0; i < impl_->scans.size(); ++i) {
    insert_rays(grid, impl_->scans[i], path[i].pose, range);
  }
  OccupancyGrid map = crop(grid.to_occupancy_grid(), geometry_for(box, res));
  map.header.frame_id = "map";
  if (!impl_->scans.empty()) map.header.stamp = impl_->scans.back().stamp;
  return map;
}

pose_graph::PoseGraph SubmapBackend::graph() const { return impl_->graph; }

std::size_t SubmapBackend::submap_count() const { return impl_->submaps.size(); }

std::size_t SubmapBackend::finished_submap_count() const {
  std::size_t n = 0;
  while (n < impl_->submaps.size() && impl_->submaps[n]->finished) ++n;
  return n;
}

pose_graph::NodeId SubmapBackend::submap_node(std::size_t submap) const {
  return impl_->submaps.at(submap)->node;
}

OccupancyGrid SubmapBackend::submap_grid(std::size_t submap) const {
  const Submap& s = *impl_->submaps.at(submap);
  if (!s.finished) throw std::out_of_range("SubmapBackend::submap_grid: submap not finished");
  OccupancyGrid g = s.grid(impl_->scans, impl_->options).to_occupancy_grid();
  g.header.frame_id = "submap";
  return g;
}

BackendStats SubmapBackend::stats() const { return impl_->stats; }

const BackendOptions& SubmapBackend::options() const { return impl_->options; }

}  // namespace sensornet::backend

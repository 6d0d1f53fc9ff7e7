#include "sensornet/fusion/registration_pipeline.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/registration/score_profile.hpp"
#ifdef SENSORNET_HAVE_PCL
#include "sensornet/registration/pcl_icp.hpp"
#endif

namespace sensornet::fusion {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void require(bool ok, const char* owner, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(owner) + "." + field + ": " + what);
}

std::string figure(const char* name, double value, const char* op, double threshold) {
  std::ostringstream out;
  out << name << " " << value << " " << op << " " << threshold;
  return out.str();
}

RegistrationResult reject(RegistrationResult r, RejectReason reason, std::string detail) {
  r.accepted = false;
  r.reason = reason;
  r.detail = std::move(detail);
  return r;
}

}  // namespace

std::string_view to_string(IcpBackend backend) {
  switch (backend) {
    case IcpBackend::kOurs: return "ours";
    case IcpBackend::kPclIcp: return "pcl_icp";
    case IcpBackend::kPclGicp: return "pcl_gicp";
  }
  return "unknown";
}

bool icp_backend_available(IcpBackend backend) {
#ifdef SENSORNET_HAVE_PCL
  (void)backend;
  return true;
#else
  return backend == IcpBackend::kOurs;
#endif
}

std::string_view to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNone: return "accepted";
    case RejectReason::kTooFewPoints: return "too few points";
    case RejectReason::kLowScore: return "low match score";
    case RejectReason::kAmbiguous: return "ambiguous";
    case RejectReason::kIcpFailed: return "icp disagrees";
    case RejectReason::kUnmapped: return "surroundings unmapped";
    case RejectReason::kContradicted: return "contradicts the robot map";
    case RejectReason::kLowOverlap: return "low overlap";
    case RejectReason::kHighRms: return "poor fit";
    case RejectReason::kDegenerate: return "degenerate";
    case RejectReason::kSlides: return "slides";
    case RejectReason::kUncertain: return "uncertain";
  }
  return "unknown";
}

void QualityThresholds::validate() const {
  const char* o = "QualityThresholds";
  require(min_search_score >= 0.0 && min_search_score <= 1.0, o, "min_search_score",
          "must be in [0, 1]");
  require(max_ambiguity > 0.0 && max_ambiguity <= 1.0, o, "max_ambiguity", "must be in (0, 1]");
  require(max_refinement_shift > 0.0, o, "max_refinement_shift", "must be > 0");
  require(max_refinement_turn > 0.0, o, "max_refinement_turn", "must be > 0");
  require(min_overlap >= 0.0 && min_overlap <= 1.0, o, "min_overlap", "must be in [0, 1]");
  require(overlap_distance > 0.0, o, "overlap_distance", "must be > 0");
  require(max_unmapped >= 0.0 && max_unmapped <= 1.0, o, "max_unmapped", "must be in [0, 1]");
  require(max_contradiction >= 0.0 && max_contradiction <= 1.0, o, "max_contradiction",
          "must be in [0, 1]");
  require(max_rms > 0.0, o, "max_rms", "must be > 0");
  require(min_degeneracy >= 0.0 && min_degeneracy <= 1.0, o, "min_degeneracy", "must be in [0, 1]");
  require(max_slide > 0.0 && std::isfinite(max_slide), o, "max_slide", "must be > 0");
  require(max_position_sigma > 0.0, o, "max_position_sigma", "must be > 0");
  require(max_heading_sigma > 0.0, o, "max_heading_sigma", "must be > 0");
}

void RegistrationOptions::validate() const {
  search.validate();
  icp.validate();
  gate.validate();
  const char* o = "RegistrationOptions";
  require(icp_backend_available(icp_backend), o, "icp_backend",
          "PCL backends need a build with PCL (libpcl-dev)");
  require(guess_window_xy > 0.0 && std::isfinite(guess_window_xy), o, "guess_window_xy",
          "must be > 0");
  require(guess_window_theta > 0.0 && std::isfinite(guess_window_theta), o, "guess_window_theta",
          "must be > 0");
  require(target_margin >= 0.0 && std::isfinite(target_margin), o, "target_margin", "must be >= 0");
}

Registrar::Registrar(const OccupancyGrid& robot_map, const RegistrationOptions& options)
    : built_(Clock::now()),
      options_((options.validate(), options)),
      searcher_(robot_map, options.search),
      robot_map_(robot_map),
      robot_points_(surface_points(robot_map, options.search.occupied_threshold)),
      robot_index_(robot_points_, std::max(robot_map.resolution, 0.05)),
      field_(options.refine_on_field ? LikelihoodField(robot_points_, options.field)
                                     : LikelihoodField({}, options.field)) {
  precompute_seconds_ = seconds_since(built_);
}

std::optional<registration::SearchWindow> Registrar::window_around(const Pose2D& guess) const {
  registration::SearchWindow w;
  w.center = guess;
  w.x_half = options_.guess_window_xy;
  w.y_half = options_.guess_window_xy;
  w.theta_half = options_.guess_window_theta;
  return w;
}

std::vector<Point2D> surface_points(const OccupancyGrid& grid, int occupied_threshold,
                                    int free_threshold) {
  std::vector<Point2D> out;
  const long w = grid.width, h = grid.height;
  if (grid.data.size() != static_cast<std::size_t>(w * h)) return out;
  auto value = [&](long x, long y) -> int {
    if (x < 0 || y < 0 || x >= w || y >= h) return -1;
    return grid.data[static_cast<std::size_t>(y * w + x)];
  };
  // Not a wall: free, or unknown (a wall next to unmapped ground may face a sensor that
  // sees what the robot did not).
  auto is_free = [&](long x, long y) {
    const int v = value(x, y);
    return v <= free_threshold;
  };
  for (long y = 0; y < h; ++y) {
    for (long x = 0; x < w; ++x) {
      if (value(x, y) < occupied_threshold) continue;
      if (!is_free(x + 1, y) && !is_free(x - 1, y) && !is_free(x, y + 1) && !is_free(x, y - 1))
        continue;
      const Point2D local{(static_cast<double>(x) + 0.5) * grid.resolution,
                          (static_cast<double>(y) + 0.5) * grid.resolution};
      out.push_back(geometry::transform(grid.origin, local));
    }
  }
  return out;
}

RegistrationResult Registrar::register_map(const OccupancyGrid& local_map,
                                           const std::optional<Pose2D>& guess) const {
  return register_map_in(local_map, guess ? window_around(*guess) : std::nullopt);
}

RegistrationResult Registrar::register_map_in(
    const OccupancyGrid& local_map, const std::optional<registration::SearchWindow>& window,
    const std::vector<Point2D>* icp_points) const {
  const int occupied = options_.search.occupied_threshold;
  return register_impl(registration::occupied_points(local_map, occupied),
                       icp_points ? *icp_points : surface_points(local_map, occupied), window,
                       &local_map);
}

RegistrationResult Registrar::register_points(
    const std::vector<Point2D>& points,
    const std::optional<registration::SearchWindow>& window) const {
  return register_impl(points, points, window, nullptr);
}

RegistrationResult Registrar::register_impl(const std::vector<Point2D>& points,
                                            const std::vector<Point2D>& icp_points,
                                            const std::optional<registration::SearchWindow>& window,
                                            const OccupancyGrid* local_map) const {
  const QualityThresholds& gate = options_.gate;
  RegistrationResult r;
  r.points = points.size();
  if (points.size() < gate.min_points) {
    return reject(r, RejectReason::kTooFewPoints,
                  figure("points", static_cast<double>(points.size()), "<",
                         static_cast<double>(gate.min_points)));
  }

  if (window) {
    // A guess whose window misses the robot map (one far off, or in another frame): there
    // is nothing to search, and saying so beats "score 0".
    const Point2D& lo = searcher_.map_min();
    const Point2D& hi = searcher_.map_max();
    const registration::SearchWindow& w = *window;
    if (!(w.center.x + w.x_half >= lo.x && w.center.x - w.x_half <= hi.x &&
          w.center.y + w.y_half >= lo.y && w.center.y - w.y_half <= hi.y)) {
      std::ostringstream out;
      out << "the guess window around (" << w.center.x << ", " << w.center.y
          << ") lies outside the robot map (x " << lo.x << " .. " << hi.x << ", y " << lo.y
          << " .. " << hi.y << ")";
      return reject(r, RejectReason::kUnmapped, out.str());
    }
  }
  const auto search_start = Clock::now();
  const registration::GlobalSearchResult found = searcher_.search(points, window);
  r.search_seconds = seconds_since(search_start);
  r.search_score = found.score;
  r.search_pose = found.pose;
  r.pose = found.pose;
  r.second_score = found.has_second ? found.second_score : 0.0;
  if (!found.found || found.score < gate.min_search_score) {
    return reject(r, RejectReason::kLowScore,
                  figure("score", found.score, "<", gate.min_search_score));
  }
  if (found.has_second && found.second_score >= gate.max_ambiguity * found.score) {
    const double d =
        std::hypot(found.second_pose.x - found.pose.x, found.second_pose.y - found.pose.y);
    std::ostringstream out;
    out << "second solution " << d << " m away scores " << found.second_score << " vs "
        << found.score << " (ratio >= " << gate.max_ambiguity << ")";
    return reject(r, RejectReason::kAmbiguous, out.str());
  }

  // ICP's target: only the robot walls the matched local map can reach (a whole
  // building's points would make the nearest-neighbour index and the normals cost more
  // than the registration).
  const auto icp_start = Clock::now();
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  for (const Point2D& p : icp_points) {
    const Point2D w = geometry::transform(found.pose, p);
    min_x = std::min(min_x, w.x);
    min_y = std::min(min_y, w.y);
    max_x = std::max(max_x, w.x);
    max_y = std::max(max_y, w.y);
  }
  const double m = options_.target_margin;
  std::vector<Point2D> target;
  for (const Point2D& p : robot_points_) {
    if (p.x >= min_x - m && p.x <= max_x + m && p.y >= min_y - m && p.y <= max_y + m) {
      target.push_back(p);
    }
  }
  registration::IcpResult icp;
  if (options_.icp_backend == IcpBackend::kOurs) {
    icp = registration::icp_point_to_line(icp_points, target, found.pose, options_.icp);
  } else {
#ifdef SENSORNET_HAVE_PCL
    registration::PclIcpOptions pcl;
    pcl.variant = options_.icp_backend == IcpBackend::kPclGicp ? registration::PclVariant::kGicp
                                                               : registration::PclVariant::kIcp;
    pcl.max_correspondence_distance = options_.icp.max_correspondence_distance;
    pcl.inlier_distance = options_.icp.min_correspondence_distance;
    icp = registration::icp_pcl(icp_points, target, found.pose, pcl);
    // PCL reports no information matrix: the gate's covariance and degeneracy come from
    // one evaluation of ours at PCL's pose (its step is discarded).
    registration::IcpOptions one = options_.icp;
    one.max_iterations = 1;
    one.max_correspondence_distance = one.min_correspondence_distance;
    const registration::IcpResult at =
        registration::icp_point_to_line(icp_points, target, icp.pose, one);
    icp.covariance = at.covariance;
    icp.degeneracy = at.degeneracy;
    icp.normal_matrix = at.normal_matrix;
    icp.rms_error = at.rms_error;
#endif
  }
  r.icp_iterations = icp.iterations;
  r.rms = icp.rms_error;
  r.degeneracy = icp.degeneracy;
  r.covariance = icp.covariance;
  const double shift = std::hypot(icp.pose.x - found.pose.x, icp.pose.y - found.pose.y);
  const double turn = std::abs(geometry::wrap_angle(icp.pose.theta - found.pose.theta));
  // Not converging within the iterations is common on lattice points (correspondences
  // flip between neighbouring cells by less than a millimetre); no inliers at all is not.
  r.icp_converged = icp.converged;
  if (icp.inliers < options_.icp.min_correspondences) {
    return reject(r, RejectReason::kIcpFailed, "icp found too few correspondences");
  }
  r.pose = icp.pose;
  if (shift > gate.max_refinement_shift) {
    return reject(r, RejectReason::kIcpFailed,
                  figure("icp shift (m)", shift, ">", gate.max_refinement_shift));
  }
  if (turn > gate.max_refinement_turn) {
    return reject(r, RejectReason::kIcpFailed,
                  figure("icp turn (rad)", turn, ">", gate.max_refinement_turn));
  }

  if (options_.refine_on_field) {
    const FieldRefinement a = refine_on_field(field_, icp_points, icp.pose, options_.field);
    const FieldRefinement b = refine_on_field(field_, icp_points, found.pose, options_.field);
    const FieldRefinement& best = b.score > a.score ? b : a;
    r.pose = best.pose;
    r.field_score = best.score;
  }
  r.icp_seconds = seconds_since(icp_start);

  std::size_t on_walls = 0;
  for (const Point2D& p : icp_points) {
    if (robot_index_.nearest(geometry::transform(r.pose, p), gate.overlap_distance)) ++on_walls;
  }
  r.overlap = icp_points.empty()
                  ? 0.0
                  : static_cast<double>(on_walls) / static_cast<double>(icp_points.size());
  measure_consistency(r, icp_points, target, local_map);
  if (r.unmapped > gate.max_unmapped) {
    return reject(r, RejectReason::kUnmapped,
                  figure("walls in unmapped ground", r.unmapped, ">", gate.max_unmapped));
  }
  if (r.walls_in_free > gate.max_contradiction) {
    return reject(
        r, RejectReason::kContradicted,
        figure("walls in robot free ground", r.walls_in_free, ">", gate.max_contradiction));
  }
  if (r.seen_through > gate.max_contradiction) {
    return reject(r, RejectReason::kContradicted,
                  figure("robot walls seen through", r.seen_through, ">", gate.max_contradiction));
  }
  if (r.overlap < gate.min_overlap) {
    return reject(r, RejectReason::kLowOverlap,
                  figure("overlap", r.overlap, "<", gate.min_overlap));
  }
  if (r.rms > gate.max_rms) {
    return reject(r, RejectReason::kHighRms, figure("rms (m)", r.rms, ">", gate.max_rms));
  }
  if (r.degeneracy < gate.min_degeneracy) {
    return reject(r, RejectReason::kDegenerate,
                  figure("degeneracy", r.degeneracy, "<", gate.min_degeneracy));
  }
  const Point2D weakest = registration::weakest_translation(icp.normal_matrix);
  r.slide = registration::ambiguous_extent(
      registration::score_profile(searcher_.fine(), points, r.pose, weakest,
                                  options_.search.second_min_distance),
      gate.max_ambiguity);
  if (r.slide > gate.max_slide) {
    std::ostringstream out;
    out << "slides: the score stays >= " << gate.max_ambiguity << " of the best " << r.slide
        << " m along (" << weakest.x << ", " << weakest.y << ") (> " << gate.max_slide << ")";
    return reject(r, RejectReason::kSlides, out.str());
  }
  const Eigen::Matrix2d xy{{r.covariance[0], r.covariance[1]}, {r.covariance[3], r.covariance[4]}};
  const double position_sigma =
      std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(xy).eigenvalues()(1)));
  const double heading_sigma = std::sqrt(std::max(0.0, r.covariance[8]));
  if (!(position_sigma <= gate.max_position_sigma)) {
    return reject(r, RejectReason::kUncertain,
                  figure("position sigma (m)", position_sigma, ">", gate.max_position_sigma));
  }
  if (!(heading_sigma <= gate.max_heading_sigma)) {
    return reject(r, RejectReason::kUncertain,
                  figure("heading sigma (rad)", heading_sigma, ">", gate.max_heading_sigma));
  }
  r.accepted = true;
  r.reason = RejectReason::kNone;
  return r;
}

void Registrar::measure_consistency(RegistrationResult& r, const std::vector<Point2D>& icp_points,
                                    const std::vector<Point2D>& target,
                                    const OccupancyGrid* local_map) const {
  const QualityThresholds& gate = options_.gate;
  constexpr int kFree = 25;  // surface_points' free threshold
  const double inv = 1.0 / robot_map_.resolution;
  std::size_t unmapped = 0, in_free = 0;
  for (const Point2D& p : icp_points) {
    const Point2D w = geometry::transform(r.pose, p);
    if (robot_index_.nearest(w, gate.overlap_distance)) continue;
    const long x = static_cast<long>(std::floor((w.x - robot_map_.origin.x) * inv));
    const long y = static_cast<long>(std::floor((w.y - robot_map_.origin.y) * inv));
    const bool inside = x >= 0 && y >= 0 && x < static_cast<long>(robot_map_.width) &&
                        y < static_cast<long>(robot_map_.height);
    const int v = inside ? robot_map_.data[static_cast<std::size_t>(y) * robot_map_.width +
                                           static_cast<std::size_t>(x)]
                         : -1;
    if (v < 0) {
      ++unmapped;
    } else if (v <= kFree) {
      ++in_free;
    }
  }
  const double n = static_cast<double>(std::max<std::size_t>(icp_points.size(), 1));
  r.unmapped = static_cast<double>(unmapped) / n;
  r.walls_in_free = static_cast<double>(in_free) / n;

  // Robot walls near the match, in the local map's cells: a wall where the sensor saw open
  // ground all around (no sensor wall within overlap_distance) is one it looked through.
  r.seen_through = 0.0;
  if (local_map == nullptr || !(local_map->resolution > 0.0)) return;
  const OccupancyGrid& g = *local_map;
  const long w = g.width, h = g.height;
  if (g.data.size() != static_cast<std::size_t>(w * h)) return;
  const long reach = static_cast<long>(std::ceil(gate.overlap_distance / g.resolution));
  const Pose2D grid_T_world =
      geometry::compose(geometry::inverse(g.origin), geometry::inverse(r.pose));
  const double ginv = 1.0 / g.resolution;
  auto value = [&](long x, long y) {
    return x < 0 || y < 0 || x >= w || y >= h ? -1 : g.data[static_cast<std::size_t>(y * w + x)];
  };
  std::size_t judged = 0, through = 0;
  for (const Point2D& p : target) {
    const Point2D q = geometry::transform(grid_T_world, p);
    const long cx = static_cast<long>(std::floor(q.x * ginv));
    const long cy = static_cast<long>(std::floor(q.y * ginv));
    if (value(cx, cy) < 0) continue;
    ++judged;
    bool open = true;
    for (long dy = -reach; dy <= reach && open; ++dy) {
      for (long dx = -reach; dx <= reach && open; ++dx) {
        const int v = value(cx + dx, cy + dy);
        open = v >= 0 && v <= kFree;
      }
    }
    through += open;
  }
  if (judged > 0) r.seen_through = static_cast<double>(through) / static_cast<double>(judged);
}

}  // namespace sensornet::fusion

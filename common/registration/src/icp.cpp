#include "sensornet/registration/icp.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/registration/point_grid_index.hpp"

namespace sensornet::registration {
namespace {

using geometry::transform;
using geometry::wrap_angle;

// Variance given to an unconstrained eigen-direction of the covariance (m^2 or rad^2).
constexpr double kUnconstrainedVariance = 1e6;

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("IcpOptions.") + field + " " + what);
}

// A row-major (x, y, theta) 3x3 of IcpOptions / IcpResult as a matrix.
Eigen::Matrix3d from_row_major(const std::array<double, 9>& m) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.data());
}

double kernel_weight(const IcpOptions& o, double r) {
  const double a = std::abs(r);
  switch (o.kernel) {
    case RobustKernel::kNone: return 1.0;
    case RobustKernel::kHuber: return a <= o.kernel_scale ? 1.0 : o.kernel_scale / a;
    case RobustKernel::kCauchy: {
      const double u = r / o.kernel_scale;
      return 1.0 / (1.0 + u * u);
    }
  }
  return 1.0;
}

std::optional<Point2D> normal_at(const PointGridIndex& index, std::size_t i,
                                 const IcpOptions& options);

// A target's normals fitted on first use: a refinement touches the few hundred target
// points near the source, not the thousands of a whole submap or map (a normal is a pure
// function of the point set, so fitting late changes nothing). One run at a time.
class LazyNormals {
 public:
  LazyNormals(const PointGridIndex& index, const IcpOptions& options)
      : index_(index), options_(options) {
    resize();
  }
  // After points were added to the index: the new ones are unfitted.
  void resize() {
    normals_.normals.resize(index_.points().size(), Point2D{});
    normals_.valid.resize(index_.points().size(), false);
    fitted_.resize(index_.points().size(), 0);
  }
  void invalidate(std::size_t i) { fitted_[i] = 0; }
  bool valid(std::size_t i) const {
    fit(i);
    return normals_.valid[i];
  }
  const Point2D& at(std::size_t i) const {
    fit(i);
    return normals_.normals[i];
  }
  const PointNormals& all() const {
    for (std::size_t i = 0; i < fitted_.size(); ++i) fit(i);
    return normals_;
  }

 private:
  void fit(std::size_t i) const {
    if (fitted_[i] != 0) return;
    const auto n = normal_at(index_, i, options_);
    normals_.normals[i] = n.value_or(Point2D{});
    normals_.valid[i] = n.has_value();
    fitted_[i] = 1;
  }
  const PointGridIndex& index_;
  const IcpOptions& options_;
  mutable PointNormals normals_;
  mutable std::vector<uint8_t> fitted_;
};

struct Correspondence {
  std::size_t source = 0;
  std::size_t target = 0;
  double squared_distance = 0.0;
};

class Matcher {
 public:
  // `prior_mean`: where options.prior_information is centred.
  Matcher(const std::vector<Point2D>& source, const PointGridIndex& index,
          const LazyNormals& normals, const IcpOptions& options, const Pose2D& prior_mean)
      : source_(source),
        options_(options),
        index_(index),
        normals_(normals),
        prior_mean_(prior_mean),
        prior_(from_row_major(options.prior_information)),
        has_prior_(!prior_.isZero()) {}

  IcpResult run(const Pose2D& initial) {
    IcpResult result;
    result.pose = initial;
    Pose2D pose = initial;
    double distance = options_.max_correspondence_distance;
    const double floor = options_.min_correspondence_distance;
    for (int it = 0; it < options_.max_iterations; ++it) {
      const double d = std::max(floor, distance);
      correspond(pose, d);
      if (corr_.size() < options_.min_correspondences) break;
      const Pose2D next =
          options_.metric == IcpMetric::kPointToLine ? point_to_line_step(pose) : procrustes();
      const double dt = std::hypot(next.x - pose.x, next.y - pose.y);
      const double dr = std::abs(wrap_angle(next.theta - pose.theta));
      pose = next;
      result.iterations = it + 1;
      if (dt < options_.translation_epsilon && dr < options_.rotation_epsilon) {
        if (d > floor) {
          distance = floor;  // settled at a coarse distance: go straight to the floor
          continue;
        }
        result.converged = true;
        break;
      }
      distance = std::max(floor, d * options_.correspondence_distance_decay);
    }
    result.pose = pose;
    evaluate(pose, result);
    if (has_prior_) {
      if (const auto remapped = to_prior_where_degenerate(pose, result)) {
        result.pose = *remapped;
        evaluate(*remapped, result);
      }
    }
    return result;
  }

 private:
  void correspond(const Pose2D& pose, double max_distance) {
    corr_.clear();
    const bool need_normal = options_.metric == IcpMetric::kPointToLine;
    const geometry::PointTransform to_target(pose);
    moved_.resize(source_.size());
    for (std::size_t i = 0; i < source_.size(); ++i) {
      moved_[i] = to_target(source_[i]);
      const auto nn = index_.nearest(moved_[i], max_distance);
      if (!nn) continue;
      if (need_normal && !normals_.valid(nn->index)) continue;
      corr_.push_back({i, nn->index, nn->squared_distance});
    }
    const double trim = max_distance > options_.min_correspondence_distance
                            ? options_.trim_fraction
                            : options_.trim_fraction_at_floor;
    if (trim < 1.0 && !corr_.empty()) {
      const auto keep =
          static_cast<std::size_t>(std::ceil(trim * static_cast<double>(corr_.size())));
      if (keep < corr_.size()) {
        std::nth_element(corr_.begin(), corr_.begin() + static_cast<std::ptrdiff_t>(keep),
                         corr_.end(), [](const Correspondence& a, const Correspondence& b) {
                           return a.squared_distance < b.squared_distance;
                         });
        corr_.resize(keep);
      }
    }
  }

  // Residual rows of one correspondence at pose (the one of the last correspond()):
  // point-to-line gives one row, point-to-point two. J is d(residual)/d(x, y, theta).
  template <typename F>
  void rows(const Pose2D& pose, const Correspondence& c, F&& emit) const {
    const Point2D& p = moved_[c.source];
    const Point2D& q = index_.points()[c.target];
    // d(R s)/d theta = perp(p - t)
    const double ax = -(p.y - pose.y);
    const double ay = p.x - pose.x;
    if (options_.metric == IcpMetric::kPointToLine) {
      const Point2D& n = normals_.at(c.target);
      const double r = n.x * (p.x - q.x) + n.y * (p.y - q.y);
      emit(Eigen::Vector3d(n.x, n.y, n.x * ax + n.y * ay), r, kernel_weight(options_, r));
    } else {
      const double w = kernel_weight(options_, std::sqrt(c.squared_distance));
      emit(Eigen::Vector3d(1.0, 0.0, ax), p.x - q.x, w);
      emit(Eigen::Vector3d(0.0, 1.0, ay), p.y - q.y, w);
    }
  }

  // Solves H delta = -g through the eigen-decomposition, leaving (near-)null directions
  // alone: a corridor does not slide along its axis.
  static Eigen::Vector3d solve(const Eigen::Matrix3d& h, const Eigen::Vector3d& g) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(h);
    const Eigen::Vector3d ev = es.eigenvalues();
    const double cutoff = std::max(ev.maxCoeff(), 0.0) * 1e-12;
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      if (ev(k) > cutoff && ev(k) > 0.0) {
        const Eigen::Vector3d v = es.eigenvectors().col(k);
        delta -= v * (v.dot(g) / ev(k));
      }
    }
    return delta;
  }

  // The converged pose with its degenerate directions taken back to the prior's mean, after
  // J. Zhang, M. Kaess, S. Singh, "On degeneracy of optimization-based state estimation
  // problems", ICRA 2016 (solution remapping): in the generalised eigenvectors of the final
  // (H, P) (V^T P V = I, V^T H V = diag(mu)) a direction with mu < 1 is one the points know
  // less well than the prior; there the prior's value is kept, in the others the points'.
  // The split is unit-free (no metres against radians). Once at the end, not in every step:
  // in a step the prior took its share of every correction (a MAP step kept a tenth of
  // each, and on FR079, where odometry claimed 20 cm per scan for a robot that was not
  // moving, those tenths crept into the submap), and remapping every step, with the wide
  // first correspondences, sent such scans off by 0.17 rad.
  // nullopt when no direction is degenerate (the pose stays, and so does its evaluation).
  std::optional<Pose2D> to_prior_where_degenerate(const Pose2D& pose,
                                                  const IcpResult& result) const {
    const Eigen::Matrix3d h = from_row_major(result.normal_matrix);
    if (!h.allFinite()) return prior_mean_;
    const Eigen::Vector3d e(pose.x - prior_mean_.x, pose.y - prior_mean_.y,
                            wrap_angle(pose.theta - prior_mean_.theta));
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> es(
        Eigen::Matrix3d(0.5 * (h + h.transpose())), prior_);
    const Eigen::Matrix3d& v = es.eigenvectors();
    const Eigen::Vector3d vpe = v.transpose() * (prior_ * e);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    bool degenerate = false;
    for (int k = 0; k < 3; ++k) {
      if (es.eigenvalues()(k) < 1.0) {
        c(k) = -vpe(k);
        degenerate = true;
      }
    }
    if (!degenerate) return std::nullopt;
    const Eigen::Vector3d delta = v * c;
    return Pose2D{pose.x + delta(0), pose.y + delta(1), wrap_angle(pose.theta + delta(2))};
  }

  Pose2D point_to_line_step(const Pose2D& pose) const {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const auto& c : corr_) {
      rows(pose, c, [&](const Eigen::Vector3d& j, double r, double w) {
        h.noalias() += w * j * j.transpose();
        g.noalias() += w * r * j;
      });
    }
    const Eigen::Vector3d delta = solve(h, g);
    return {pose.x + delta(0), pose.y + delta(1), wrap_angle(pose.theta + delta(2))};
  }

  // Closed-form weighted 2D Procrustes on the current correspondences (absolute pose).
  Pose2D procrustes() const {
    double sw = 0.0, sx = 0.0, sy = 0.0, qx = 0.0, qy = 0.0;
    std::vector<double> w(corr_.size());
    for (std::size_t k = 0; k < corr_.size(); ++k) {
      w[k] = kernel_weight(options_, std::sqrt(corr_[k].squared_distance));
      const Point2D& s = source_[corr_[k].source];
      const Point2D& q = index_.points()[corr_[k].target];
      sw += w[k];
      sx += w[k] * s.x;
      sy += w[k] * s.y;
      qx += w[k] * q.x;
      qy += w[k] * q.y;
    }
    sx /= sw;
    sy /= sw;
    qx /= sw;
    qy /= sw;
    double dot = 0.0, cross = 0.0;
    for (std::size_t k = 0; k < corr_.size(); ++k) {
      const Point2D& s = source_[corr_[k].source];
      const Point2D& q = index_.points()[corr_[k].target];
      const double ax = s.x - sx, ay = s.y - sy, bx = q.x - qx, by = q.y - qy;
      dot += w[k] * (ax * bx + ay * by);
      cross += w[k] * (ax * by - ay * bx);
    }
    const double theta = std::atan2(cross, dot);
    const double c = std::cos(theta), s = std::sin(theta);
    return {qx - (c * sx - s * sy), qy - (s * sx + c * sy), wrap_angle(theta)};
  }

  void evaluate(const Pose2D& pose, IcpResult& result) {
    correspond(pose, options_.min_correspondence_distance);
    result.inliers = corr_.size();
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    double sum_r2 = 0.0, sum_wr2 = 0.0, lever2 = 0.0;
    std::size_t n_rows = 0;
    for (const auto& c : corr_) {
      rows(pose, c, [&](const Eigen::Vector3d& j, double r, double w) {
        h.noalias() += w * j * j.transpose();
        sum_r2 += r * r;
        sum_wr2 += w * r * r;
        ++n_rows;
      });
      const Point2D& p = moved_[c.source];
      lever2 += (p.x - pose.x) * (p.x - pose.x) + (p.y - pose.y) * (p.y - pose.y);
    }
    if (n_rows == 0) {
      result.rms_error = 0.0;
      result.converged = false;
      result.degeneracy = 0.0;
      result.covariance.fill(0.0);
      result.normal_matrix.fill(0.0);
      for (int k = 0; k < 3; ++k)
        result.covariance[static_cast<std::size_t>(4 * k)] = kUnconstrainedVariance;
      return;
    }
    result.rms_error = std::sqrt(sum_r2 / static_cast<double>(n_rows));
    const double sigma2 = n_rows > 3 ? sum_wr2 / static_cast<double>(n_rows - 3) : 0.0;

    const double lever = std::sqrt(lever2 / static_cast<double>(corr_.size()));
    const Eigen::Vector3d scale(1.0, 1.0, lever > 1e-9 ? 1.0 / lever : 1.0);
    const Eigen::Matrix3d hs = scale.asDiagonal() * h * scale.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ess(hs);
    const double lmax = ess.eigenvalues().maxCoeff();
    result.degeneracy = lmax > 0.0 ? std::max(0.0, ess.eigenvalues().minCoeff()) / lmax : 0.0;

    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(h);
    const double hmax = es.eigenvalues().maxCoeff();
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const double ev = es.eigenvalues()(k);
      const double var = (ev > hmax * 1e-12 && ev > 0.0) ? sigma2 / ev : kUnconstrainedVariance;
      cov += var * es.eigenvectors().col(k) * es.eigenvectors().col(k).transpose();
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        result.covariance[static_cast<std::size_t>(3 * r + c)] = cov(r, c);
        result.normal_matrix[static_cast<std::size_t>(3 * r + c)] = h(r, c);
      }
    }
  }

  const std::vector<Point2D>& source_;
  const IcpOptions& options_;
  const PointGridIndex& index_;
  const LazyNormals& normals_;
  std::vector<Correspondence> corr_;
  std::vector<Point2D> moved_;  // source points at the pose of the last correspond()
  Pose2D prior_mean_;
  Eigen::Matrix3d prior_;
  bool has_prior_;
};

// Smoothed histogram of line orientations (mod pi) of the valid normals.
std::vector<double> orientation_histogram(const PointNormals& n, std::size_t bins,
                                          double sigma_bins) {
  std::vector<double> h(bins, 0.0);
  const double b = static_cast<double>(bins);
  for (std::size_t i = 0; i < n.normals.size(); ++i) {
    if (!n.valid[i]) continue;
    double phi = std::atan2(n.normals[i].y, n.normals[i].x);
    phi = std::fmod(phi + 2.0 * M_PI, M_PI);
    auto k = static_cast<std::size_t>(std::floor(phi / M_PI * b));
    if (k >= bins) k = bins - 1;
    h[k] += 1.0;
  }
  if (sigma_bins <= 0.0) return h;
  const auto half = static_cast<std::ptrdiff_t>(std::ceil(3.0 * sigma_bins));
  std::vector<double> kernel;
  for (std::ptrdiff_t d = -half; d <= half; ++d) {
    const double x = static_cast<double>(d) / sigma_bins;
    kernel.push_back(std::exp(-0.5 * x * x));
  }
  std::vector<double> out(bins, 0.0);
  const auto nb = static_cast<std::ptrdiff_t>(bins);
  for (std::ptrdiff_t i = 0; i < nb; ++i) {
    double acc = 0.0;
    for (std::ptrdiff_t d = -half; d <= half; ++d) {
      const std::ptrdiff_t j = ((i + d) % nb + nb) % nb;
      acc += kernel[static_cast<std::size_t>(d + half)] * h[static_cast<std::size_t>(j)];
    }
    out[static_cast<std::size_t>(i)] = acc;
  }
  return out;
}

// Candidate headings (absolute) from the orientation-histogram correlation, best first.
std::vector<double> rotation_candidates(const PointNormals& source, const PointNormals& target,
                                        double initial, const RotationSearchOptions& o) {
  const std::size_t bins = o.histogram_bins;
  const auto hs = orientation_histogram(source, bins, o.smoothing_bins);
  const auto ht = orientation_histogram(target, bins, o.smoothing_bins);
  std::vector<double> c(bins, 0.0);
  for (std::size_t k = 0; k < bins; ++k) {
    double acc = 0.0;
    for (std::size_t b = 0; b < bins; ++b) acc += hs[b] * ht[(b + k) % bins];
    c[k] = acc;
  }
  struct Peak {
    double value;
    double theta;
  };
  std::vector<Peak> peaks;
  const double bin_width = M_PI / static_cast<double>(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const double l = c[(k + bins - 1) % bins];
    const double m = c[k];
    const double r = c[(k + 1) % bins];
    if (!(m > 0.0 && m >= l && m > r)) continue;
    const double denom = l - 2.0 * m + r;
    const double offset = denom < 0.0 ? 0.5 * (l - r) / denom : 0.0;  // parabola vertex
    const double shift = (static_cast<double>(k) + offset) * bin_width;
    // The shift is a rotation mod pi: take every representative within range of initial.
    double base = initial + std::remainder(shift - initial, M_PI);
    for (int m2 = -2; m2 <= 2; ++m2) {
      const double theta = base + m2 * M_PI;
      if (std::abs(theta - initial) <= o.max_rotation) peaks.push_back({m, theta});
    }
  }
  std::sort(peaks.begin(), peaks.end(),
            [](const Peak& a, const Peak& b) { return a.value > b.value; });
  std::vector<double> out;
  for (const auto& p : peaks) {
    if (out.size() >= o.candidates) break;
    out.push_back(p.theta);
  }
  return out;
}

// Clearly more inliers (by over 10 %) first; then converged over not converged (a run
// that hit max_iterations is usually cycling between correspondence sets); then more
// inliers, then lower RMS.
bool better(const IcpResult& a, const IcpResult& b) {
  const double na = static_cast<double>(a.inliers);
  const double nb = static_cast<double>(b.inliers);
  if (std::abs(na - nb) > 0.1 * std::max(na, nb)) return na > nb;
  if (a.converged != b.converged) return a.converged;
  if (a.inliers != b.inliers) return a.inliers > b.inliers;
  return a.rms_error < b.rms_error;
}

}  // namespace

void IcpOptions::validate() const {
  require(max_iterations > 0, "max_iterations", "must be > 0");
  require(translation_epsilon > 0.0 && std::isfinite(translation_epsilon), "translation_epsilon",
          "must be > 0");
  require(rotation_epsilon > 0.0 && std::isfinite(rotation_epsilon), "rotation_epsilon",
          "must be > 0");
  require(min_correspondence_distance > 0.0 && std::isfinite(min_correspondence_distance),
          "min_correspondence_distance", "must be > 0");
  require(max_correspondence_distance >= min_correspondence_distance &&
              std::isfinite(max_correspondence_distance),
          "max_correspondence_distance", "must be >= min_correspondence_distance");
  require(correspondence_distance_decay > 0.0 && correspondence_distance_decay <= 1.0,
          "correspondence_distance_decay", "must be in (0, 1]");
  require(trim_fraction > 0.0 && trim_fraction <= 1.0, "trim_fraction", "must be in (0, 1]");
  require(trim_fraction_at_floor > 0.0 && trim_fraction_at_floor <= 1.0, "trim_fraction_at_floor",
          "must be in (0, 1]");
  require(kernel == RobustKernel::kNone || (kernel_scale > 0.0 && std::isfinite(kernel_scale)),
          "kernel_scale", "must be > 0 with a robust kernel");
  require(normal_neighbours >= 3, "normal_neighbours", "must be >= 3");
  require(normal_radius > 0.0 && std::isfinite(normal_radius), "normal_radius", "must be > 0");
  require(normal_max_eigen_ratio > 0.0 && normal_max_eigen_ratio <= 1.0, "normal_max_eigen_ratio",
          "must be in (0, 1]");
  require(grid_cell_size > 0.0 && std::isfinite(grid_cell_size), "grid_cell_size", "must be > 0");
  require(min_correspondences >= 3, "min_correspondences", "must be >= 3");
  require(rotation_search.max_rotation >= 0.0 && std::isfinite(rotation_search.max_rotation),
          "rotation_search.max_rotation", "must be >= 0");
  require(rotation_search.histogram_bins >= 8, "rotation_search.histogram_bins", "must be >= 8");
  require(rotation_search.smoothing_bins >= 0.0, "rotation_search.smoothing_bins", "must be >= 0");
  const Eigen::Matrix3d prior = from_row_major(prior_information);
  const bool has_prior = !prior.isZero();
  require(
      prior.allFinite() && prior.isApprox(prior.transpose()) &&
          (!has_prior ||
           Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(prior).eigenvalues().minCoeff() > 0.0),
      "prior_information", "must be all zero, or finite, symmetric and positive definite");
  require(!has_prior || metric == IcpMetric::kPointToLine, "prior_information",
          "needs metric point-to-line");
}

namespace {

// The normal of point i from its neighbourhood in `index` (see IcpOptions), or nullopt.
std::optional<Point2D> normal_at(const PointGridIndex& index, std::size_t i,
                                 const IcpOptions& options) {
  const std::vector<Point2D>& points = index.points();
  const auto nb = index.k_nearest(points[i], options.normal_neighbours, options.normal_radius);
  if (nb.size() < 3) return std::nullopt;
  double mx = 0.0, my = 0.0;
  for (const auto& n : nb) {
    mx += points[n.index].x;
    my += points[n.index].y;
  }
  const double cnt = static_cast<double>(nb.size());
  mx /= cnt;
  my /= cnt;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (const auto& n : nb) {
    const double dx = points[n.index].x - mx;
    const double dy = points[n.index].y - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  // Closed-form eigen-decomposition of the 2x2 scatter matrix.
  const double tr = sxx + syy;
  const double disc = std::sqrt(std::max(0.0, 0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy));
  const double lmax = 0.5 * tr + disc;
  const double lmin = std::max(0.0, 0.5 * tr - disc);
  if (!(lmax > 0.0) || lmin > options.normal_max_eigen_ratio * lmax) return std::nullopt;
  // Line direction: angle of the major axis; the normal is perpendicular to it.
  const double phi = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  return Point2D{-std::sin(phi), std::cos(phi)};
}

// A run that cannot start: the initial pose, every direction unconstrained.
IcpResult not_started(const Pose2D& initial) {
  IcpResult result;
  result.pose = initial;
  result.covariance = {kUnconstrainedVariance, 0, 0, 0, kUnconstrainedVariance, 0, 0, 0,
                       kUnconstrainedVariance};
  return result;
}

}  // namespace

PointNormals estimate_normals(const std::vector<Point2D>& points, const IcpOptions& options) {
  if (points.empty()) return {};
  const PointGridIndex index(points, options.grid_cell_size);
  return LazyNormals(index, options).all();
}

struct IcpTarget::Impl {
  IcpOptions options;
  PointGridIndex index;
  LazyNormals normals;
  Impl(const IcpOptions& o, const std::vector<Point2D>& points)
      : options(o), index(points, o.grid_cell_size), normals(index, options) {}
};

IcpTarget::IcpTarget(const std::vector<Point2D>& points, const IcpOptions& options) {
  options.validate();
  impl_ = std::make_unique<Impl>(options, points);
}

IcpTarget::~IcpTarget() = default;

void IcpTarget::add(const std::vector<Point2D>& points) {
  if (points.empty()) return;
  Impl& t = *impl_;
  const std::size_t first = t.index.points().size();
  for (const Point2D& p : points) t.index.add(p);
  t.normals.resize();
  if (t.options.metric != IcpMetric::kPointToLine) return;
  // A point's normal changes only if a new point falls within normal_radius of it (its
  // k nearest are taken within that radius): those are fitted again when next used.
  for (std::size_t i = first; i < t.index.points().size(); ++i) {
    for (const Neighbour& n :
         t.index.k_nearest(t.index.points()[i], std::numeric_limits<std::size_t>::max(),
                           t.options.normal_radius)) {
      if (n.index < first) t.normals.invalidate(n.index);
    }
  }
}

const std::vector<Point2D>& IcpTarget::points() const { return impl_->index.points(); }

double IcpTarget::likelihood(const std::vector<Point2D>& source, const Pose2D& pose,
                             double sigma) const {
  if (!(std::isfinite(sigma) && sigma > 0.0)) {
    throw std::invalid_argument("IcpTarget::likelihood: sigma must be finite and > 0");
  }
  if (source.empty()) return 0.0;
  const geometry::PointTransform to_target(pose);
  const double reach = 3.0 * sigma;
  double sum = 0.0;
  for (const Point2D& p : source) {
    if (const auto n = impl_->index.nearest(to_target(p), reach)) {
      sum += std::exp(-0.5 * n->squared_distance / (sigma * sigma));
    }
  }
  return sum / static_cast<double>(source.size());
}

const PointNormals& IcpTarget::normals() const { return impl_->normals.all(); }

void IcpTarget::check_compatible(const IcpOptions& o) const {
  const IcpOptions& t = impl_->options;
  require(o.metric == t.metric, "metric", "differs from the IcpTarget's");
  require(o.grid_cell_size == t.grid_cell_size, "grid_cell_size", "differs from the IcpTarget's");
  if (o.metric == IcpMetric::kPointToLine) {
    require(o.normal_neighbours == t.normal_neighbours && o.normal_radius == t.normal_radius &&
                o.normal_max_eigen_ratio == t.normal_max_eigen_ratio,
            "normal_*", "differ from the IcpTarget's");
  }
}

IcpResult icp_point_to_line(const std::vector<Point2D>& source, const std::vector<Point2D>& target,
                            const Pose2D& initial, const IcpOptions& options) {
  options.validate();
  // Checked before the target is built: too few points give a result, not an index error.
  if (source.size() < options.min_correspondences || target.size() < options.min_correspondences) {
    return not_started(initial);
  }
  return icp_point_to_line(source, IcpTarget(target, options), initial, options);
}

IcpResult icp_point_to_line(const std::vector<Point2D>& source, const IcpTarget& target,
                            const Pose2D& initial, const IcpOptions& options) {
  options.validate();
  target.check_compatible(options);
  if (source.size() < options.min_correspondences ||
      target.points().size() < options.min_correspondences) {
    return not_started(initial);
  }
  Matcher matcher(source, target.impl_->index, target.impl_->normals, options, initial);
  IcpResult result = matcher.run(initial);
  if (!options.rotation_search.enabled) return result;

  const PointNormals target_normals = options.metric == IcpMetric::kPointToLine
                                          ? target.impl_->normals.all()
                                          : estimate_normals(target.points(), options);
  const PointNormals source_normals = estimate_normals(source, options);
  const auto headings =
      rotation_candidates(source_normals, target_normals, initial.theta, options.rotation_search);
  std::size_t runs = 1;
  for (const double theta : headings) {
    if (std::abs(wrap_angle(theta - initial.theta)) < 1e-3) continue;  // the initial run
    ++runs;
    IcpResult r = matcher.run({initial.x, initial.y, wrap_angle(theta)});
    if (better(r, result)) result = r;
  }
  result.rotation_candidates = runs;
  return result;
}

}  // namespace sensornet::registration

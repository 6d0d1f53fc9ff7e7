// score_profile: the correlative score along a line of translations (see the header).
#include "sensornet/registration/score_profile.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace sensornet::registration {

ScoreProfile score_profile(const PrecomputationGrids& grid, const std::vector<Point2D>& points,
                           const Pose2D& pose, const Point2D& direction, double half_range) {
  const double norm = std::hypot(direction.x, direction.y);
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    throw std::invalid_argument("score_profile: direction must be finite and non-zero");
  }
  if (!(half_range >= 0.0) || !std::isfinite(half_range)) {
    throw std::invalid_argument("score_profile: half_range must be finite and >= 0");
  }
  const double r = grid.resolution();
  const double ux = direction.x / norm;
  const double uy = direction.y / norm;
  const auto steps = static_cast<long>(std::floor(half_range / r));
  const DiscreteScan scan = grid.discretize(points, pose.theta);
  const double full = 255.0 * static_cast<double>(points.size());
  ScoreProfile p;
  p.offsets.reserve(static_cast<std::size_t>(2 * steps + 1));
  p.scores.reserve(static_cast<std::size_t>(2 * steps + 1));
  for (long k = -steps; k <= steps; ++k) {
    const double s = static_cast<double>(k) * r;
    // The nearest translation of the grid's lattice (cell ix at origin + ix * r).
    const auto ix = static_cast<int32_t>(std::lround((pose.x + s * ux - grid.origin().x) / r));
    const auto iy = static_cast<int32_t>(std::lround((pose.y + s * uy - grid.origin().y) / r));
    p.offsets.push_back(s);
    p.scores.push_back(full > 0.0 ? grid.score(scan, ix, iy, 0) / full : 0.0);
  }
  return p;
}

double ambiguous_extent(const ScoreProfile& profile, double ratio) {
  if (profile.scores.empty()) return 0.0;
  const double bar = ratio * profile.scores[profile.centre()];
  double extent = 0.0;
  for (std::size_t i = 0; i < profile.scores.size(); ++i) {
    if (profile.scores[i] >= bar) extent = std::max(extent, std::abs(profile.offsets[i]));
  }
  return extent;
}

Point2D weakest_translation(const std::array<double, 9>& m) {
  const double a = m[0];
  const double b = 0.5 * (m[1] + m[3]);
  const double c = m[4];
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) || a + c <= 0.0)
    return {1.0, 0.0};
  // Smallest eigenvalue of [[a b] [b c]] and its eigenvector.
  const double mean = 0.5 * (a + c);
  const double half_diff = 0.5 * (a - c);
  const double lambda = mean - std::hypot(half_diff, b);
  // (b, lambda - a) and (lambda - c, b) are both eigenvectors; take the better conditioned.
  Point2D v =
      std::abs(a - lambda) > std::abs(c - lambda) ? Point2D{b, lambda - a} : Point2D{lambda - c, b};
  const double n = std::hypot(v.x, v.y);
  if (!(n > 0.0)) return a <= c ? Point2D{1.0, 0.0} : Point2D{0.0, 1.0};
  return {v.x / n, v.y / n};
}

}  // namespace sensornet::registration

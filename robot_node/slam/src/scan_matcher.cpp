#include "sensornet/slam/scan_matcher.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::slam {

void MatcherOptions::validate() const {
  auto check = [](bool ok, const char* field, double v) {
    if (!ok) {
      throw std::invalid_argument(std::string("slam.matcher.") + field +
                                  " out of range: " + std::to_string(v));
    }
  };
  check(angular_search >= 0.0 && angular_search < 1.0, "angular_search", angular_search);
  check(angular_search_step > 0.0, "angular_search_step", angular_search_step);
  check(linear_step > 0.0, "linear_step", linear_step);
  check(angular_step > 0.0, "angular_step", angular_step);
  check(refinements >= 0 && refinements <= 20, "refinements", refinements);
  check(max_evaluations >= 1, "max_evaluations", max_evaluations);
  check(z_random > 0.0 && z_random < 1.0, "z_random", z_random);
  check(temperature > 0.0, "temperature", temperature);
  check(heading_prior_dof >= 0.0 && heading_prior_dof <= 1e6, "heading_prior_dof",
        heading_prior_dof);
}

namespace {
constexpr int kLogTableSize = 1024;
}

ScanMatcher::ScanMatcher(const MatcherOptions& options) : options_(options) {
  options_.validate();
  // log() per beam and candidate was a tenth of the run time: a table with linear
  // interpolation is exact to 1e-6 here.
  log_table_.resize(kLogTableSize + 2);
  for (int i = 0; i <= kLogTableSize + 1; ++i) {
    const double f = std::min(1.0, static_cast<double>(i) / kLogTableSize);
    log_table_[static_cast<std::size_t>(i)] =
        std::log(options_.z_random + (1.0 - options_.z_random) * f);
  }
}

double ScanMatcher::score(const ParticleMap& map, const std::vector<Point2D>& points,
                          const Pose2D& pose) const {
  if (points.empty()) return 0.0;
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  double sum = 0.0;
  for (const auto& p : points)
    sum += map.field(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y);
  return sum / static_cast<double>(points.size());
}

double ScanMatcher::log_likelihood(const ParticleMap& map, const std::vector<Point2D>& points,
                                   const Pose2D& pose) const {
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  double sum = 0.0;
  for (const auto& p : points) {
    const double u =
        map.field(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y) * kLogTableSize;
    const auto i = static_cast<std::size_t>(u);
    const double a = u - static_cast<double>(i);
    sum += (1.0 - a) * log_table_[i] + a * log_table_[i + 1];
  }
  return sum / options_.temperature;
}

MatchResult ScanMatcher::match(const ParticleMap& map, const std::vector<Point2D>& points,
                               const Pose2D& start, const MatchPrior* prior) const {
  const auto objective = [&](const Pose2D& p) {
    if (prior == nullptr) return score(map, points, p);
    const double ex = (p.x - prior->mean.x) / prior->sigma_xy;
    const double ey = (p.y - prior->mean.y) / prior->sigma_xy;
    const double et = geometry::wrap_angle(p.theta - prior->mean.theta) / prior->sigma_theta;
    const double nu = options_.heading_prior_dof;
    const double heading = nu > 0.0 ? 0.5 * (nu + 1.0) * std::log1p(et * et / nu) : 0.5 * et * et;
    return log_likelihood(map, points, p) - 0.5 * (ex * ex + ey * ey) - heading;
  };
  Pose2D best_pose = start;
  double best_value = objective(start);
  int evaluations = 1;
  // Heading errors are what odometry gets most wrong and what moves far points most:
  // scan a window of headings first, then climb from the best one.
  if (options_.angular_search > 0.0) {
    const int n =
        static_cast<int>(std::lround(options_.angular_search / options_.angular_search_step));
    for (int k = -n; k <= n; ++k) {
      if (k == 0) continue;
      const Pose2D p{start.x, start.y,
                     geometry::wrap_angle(start.theta + k * options_.angular_search_step)};
      const double v = objective(p);
      ++evaluations;
      if (v > best_value) {
        best_value = v;
        best_pose = p;
      }
    }
  }
  double lin = options_.linear_step;
  double ang = options_.angular_step;
  int halvings = 0;
  while (halvings <= options_.refinements && evaluations < options_.max_evaluations) {
    const std::array<Pose2D, 6> moves{
        {{lin, 0, 0}, {-lin, 0, 0}, {0, lin, 0}, {0, -lin, 0}, {0, 0, ang}, {0, 0, -ang}}};
    Pose2D candidate_best = best_pose;
    double candidate_value = best_value;
    for (const auto& m : moves) {
      const Pose2D p{best_pose.x + m.x, best_pose.y + m.y,
                     geometry::wrap_angle(best_pose.theta + m.theta)};
      const double v = objective(p);
      ++evaluations;
      if (v > candidate_value) {
        candidate_value = v;
        candidate_best = p;
      }
    }
    if (candidate_value > best_value) {
      best_pose = candidate_best;
      best_value = candidate_value;
    } else {
      lin *= 0.5;
      ang *= 0.5;
      ++halvings;
    }
  }
  return {best_pose, prior == nullptr ? best_value : score(map, points, best_pose), evaluations};
}

}  // namespace sensornet::slam

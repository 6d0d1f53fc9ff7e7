#include "scan_matcher.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::slam {

void MatcherOptions::validate() const {
  auto check = [](bool ok, const char* field, double v) {
    if (!ok) {
      throw std::invalid_argument(std::string("slam.matcher.") + field + " out of range: " + std::to_string(v));
    }
  };
  check(linear_step > 0.0, "linear_step", linear_step);
  check(angular_step > 0.0, "angular_step", angular_step);
  check(refinements >= 0 && refinements <= 20, "refinements", refinements);
  check(max_evaluations >= 1, "max_evaluations", max_evaluations);
  check(z_random > 0.0 && z_random < 1.0, "z_random", z_random);
  check(temperature > 0.0, "temperature", temperature);
}

ScanMatcher::ScanMatcher(const MatcherOptions& options) : options_(options) { options_.validate(); }

double ScanMatcher::score(const ParticleMap& map, const std::vector<Point2D>& points,
                          const Pose2D& pose) const {
  if (points.empty()) return 0.0;
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  double sum = 0.0;
  for (const auto& p : points) sum += map.field(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y);
  return sum / static_cast<double>(points.size());
}

double ScanMatcher::log_likelihood(const ParticleMap& map, const std::vector<Point2D>& points,
                                   const Pose2D& pose) const {
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  const double zr = options_.z_random;
  double sum = 0.0;
  for (const auto& p : points) {
    sum += std::log(zr + (1.0 - zr) * map.field(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y));
  }
  return sum / options_.temperature;
}

MatchResult ScanMatcher::match(const ParticleMap& map, const std::vector<Point2D>& points,
                               const Pose2D& start) const {
  MatchResult best{start, score(map, points, start), 1};
  double lin = options_.linear_step;
  double ang = options_.angular_step;
  int halvings = 0;
  while (halvings <= options_.refinements && best.evaluations < options_.max_evaluations) {
    const std::array<Pose2D, 6> moves{{{lin, 0, 0}, {-lin, 0, 0}, {0, lin, 0}, {0, -lin, 0},
                                        {0, 0, ang}, {0, 0, -ang}}};
    Pose2D candidate_best = best.pose;
    double candidate_score = best.score;
    for (const auto& m : moves) {
      const Pose2D p{best.pose.x + m.x, best.pose.y + m.y, geometry::wrap_angle(best.pose.theta + m.theta)};
      const double sc = score(map, points, p);
      ++best.evaluations;
      if (sc > candidate_score) {
        candidate_score = sc;
        candidate_best = p;
      }
    }
    if (candidate_score > best.score) {
      best.pose = candidate_best;
      best.score = candidate_score;
    } else {
      lin *= 0.5;
      ang *= 0.5;
      ++halvings;
    }
  }
  return best;
}

}  // namespace sensornet::slam

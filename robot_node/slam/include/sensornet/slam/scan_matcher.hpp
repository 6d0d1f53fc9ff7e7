#pragma once
// Scan-to-map matching against a particle's likelihood field: hill climbing with
// step halving from a start pose, as in GMapping's matcher (Grisetti, Stachniss &
// Burgard 2007), with the field's bilinear interpolation giving sub-cell precision.

#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/slam/particle_map.hpp"

namespace sensornet::slam {

struct MatcherOptions {
  double angular_search = 0.0;        // rad: heading window scanned before the climb (0: none)
  double angular_search_step = 0.01;  // rad
  double linear_step = 0.1;           // m: first step of the climb
  double angular_step = 0.05;         // rad
  int refinements = 6;                // step halvings before giving up on improving
  int max_evaluations = 400;          // bound on score evaluations per match
  double z_random = 0.05;             // likelihood floor per beam (unexplained returns)
  double temperature = 15.0;          // likelihoods are divided by this: beams are not independent
  // Degrees of freedom of a match prior's heading term: Student-t (0: Gaussian). Wheels
  // that slip while turning report a fraction of the rotation (FR079: 5-10 deg per scan
  // against the odometry's 1-3 while the robot spins), far beyond a Gaussian's tail,
  // and a scan sees heading well almost everywhere; a heavy tail lets a clear match
  // win there while the prior still holds a heading the scan cannot tell.
  double heading_prior_dof = 3.0;
  void validate() const;
};

// A prior on the matched pose (the motion model's prediction and spread): Gaussian in
// position, Student-t in heading (MatcherOptions::heading_prior_dof). With it the climb
// maximises the posterior, log-likelihood + log-prior, instead of the mean field value:
// along a corridor the scan says nothing and the prior keeps the pose, where the
// likelihood alone lets it slide.
struct MatchPrior {
  Pose2D mean;
  double sigma_xy = 1.0;     // m
  double sigma_theta = 1.0;  // rad
};

struct MatchResult {
  Pose2D pose;
  double score = 0.0;  // mean field value over the points, 0..1
  int evaluations = 0;
};

class ScanMatcher {
 public:
  explicit ScanMatcher(const MatcherOptions& options);

  // Mean field value of `points` (lidar frame) seen from `pose`, 0..1.
  double score(const ParticleMap& map, const std::vector<Point2D>& points,
               const Pose2D& pose) const;
  // Observation log-likelihood (tempered) of `points` from `pose`.
  double log_likelihood(const ParticleMap& map, const std::vector<Point2D>& points,
                        const Pose2D& pose) const;
  MatchResult match(const ParticleMap& map, const std::vector<Point2D>& points, const Pose2D& start,
                    const MatchPrior* prior = nullptr) const;
  const MatcherOptions& options() const { return options_; }

 private:
  MatcherOptions options_;
  std::vector<double> log_table_;  // log(z_random + (1 - z_random) f) on a grid of f
};

}  // namespace sensornet::slam

#include "sensornet/slam/fastslam.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/slam/resampling.hpp"

namespace sensornet::slam {

// The ancestry tree of paths: a particle's path is a chain of nodes, shared with the
// particles that descend from the same ancestor.
struct FastSlam::PathNode {
  TimedPose2D pose;
  std::shared_ptr<const PathNode> parent;
  ~PathNode() {
    // Unlink iteratively: a chain of thousands of nodes would overflow the stack.
    auto p = std::move(parent);
    while (p && p.use_count() == 1) {
      auto next = std::move(const_cast<PathNode&>(*p).parent);
      p = std::move(next);
    }
  }
};

struct FastSlam::Particle {
  Pose2D pose;
  double log_weight = 0.0;
  ParticleMap map;
  std::shared_ptr<const PathNode> path;
};

void FastSlamOptions::validate() const {
  auto fail = [](const char* field, double v) {
    throw std::invalid_argument(std::string("slam.") + field +
                                " out of range: " + std::to_string(v));
  };
  if (particles < 1 || particles > 10000) fail("particles", particles);
  if (!(linear_update > 0.0)) fail("linear_update", linear_update);
  if (!(angular_update > 0.0)) fail("angular_update", angular_update);
  if (!(resample_threshold >= 0.0 && resample_threshold <= 1.0))
    fail("resample_threshold", resample_threshold);
  if (!(min_match_score >= 0.0 && min_match_score < 1.0)) fail("min_match_score", min_match_score);
  if (!(proposal_linear > 0.0)) fail("proposal_linear", proposal_linear);
  if (!(proposal_angular > 0.0)) fail("proposal_angular", proposal_angular);
  map.validate();
  matcher.validate();
  motion.validate();
  scan.validate();
}

FastSlam::FastSlam(const FastSlamOptions& options)
    : options_((options.validate(), options)),
      matcher_(options.matcher),
      motion_(options.motion),
      workers_(options.threads),
      failed_(static_cast<std::size_t>(options.particles), 0),
      scores_(static_cast<std::size_t>(options.particles), 0.0),
      evaluations_(static_cast<std::size_t>(options.particles), 0) {
  particles_.reserve(static_cast<std::size_t>(options.particles));
  for (int i = 0; i < options.particles; ++i)
    particles_.push_back(Particle{{}, 0.0, ParticleMap(options.map), nullptr});
}

FastSlam::~FastSlam() = default;

std::size_t FastSlam::best_particle() const {
  std::size_t best = best_ < particles_.size() ? best_ : 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_[i].log_weight > particles_[best].log_weight) best = i;
  }
  return best;
}

Pose2D FastSlam::pose() const {
  const auto& p = particles_[best_particle()];
  return p.path ? p.path->pose.pose : p.pose;
}

std::vector<TimedPose2D> FastSlam::trajectory() const {
  std::vector<TimedPose2D> out;
  for (const PathNode* n = particles_[best_particle()].path.get(); n != nullptr;
       n = n->parent.get()) {
    out.push_back(n->pose);
  }
  std::reverse(out.begin(), out.end());
  return out;
}

OccupancyGrid FastSlam::map() const { return particles_[best_particle()].map.to_occupancy_grid(); }

void FastSlam::add_scan(const LaserScan& scan, const Pose2D& odometry,
                        const std::function<Pose2D(double)>& odometry_at) {
  ++stats_.scans;
  std::optional<ProcessedScan> processed;
  if (options_.track_scans || observer_) processed = preprocess(scan, options_.scan, odometry_at);
  place(scan, odometry, processed, odometry_at);
  if (observer_) {
    // The motion along the best particle's own path: its previous pose is its own, even
    // when another particle was the best one at the previous scan.
    const PathNode* node = particles_[best_particle()].path.get();
    const Pose2D motion =
        node->parent ? geometry::between(node->parent->pose.pose, node->pose.pose) : Pose2D{};
    observer_(scan.header.stamp, motion, *processed);
  }
}

void FastSlam::place(const LaserScan& scan, const Pose2D& odometry,
                     std::optional<ProcessedScan>& processed,
                     const std::function<Pose2D(double)>& odometry_at) {
  if (!last_step_odometry_) {
    if (!processed) processed = preprocess(scan, options_.scan, odometry_at);
    step(*processed, odometry);
    last_step_odometry_ = odometry;
    last_scan_odometry_ = odometry;
    tracked_ = tracked_at_step_ = odometry;
    append_path(scan.header.stamp, {});
    return;
  }
  if (options_.track_scans) {
    track(*processed, odometry);
  } else {
    tracked_ = geometry::compose(tracked_, geometry::between(last_scan_odometry_, odometry));
  }
  last_scan_odometry_ = odometry;
  const Pose2D moved = geometry::between(tracked_at_step_, tracked_);
  if (std::hypot(moved.x, moved.y) >= options_.linear_update ||
      std::fabs(moved.theta) >= options_.angular_update) {
    if (!processed) processed = preprocess(scan, options_.scan, odometry_at);
    step(*processed, tracked_);
    last_step_odometry_ = odometry;
    // The filter's answer is where tracking goes on from.
    tracked_ = tracked_at_step_ = particles_[best_particle()].pose;
    append_path(scan.header.stamp, {});
    return;
  }
  append_path(scan.header.stamp, moved);
}

void FastSlam::track(const ProcessedScan& scan, const Pose2D& odometry) {
  const OdometryDelta d = decompose(last_scan_odometry_, odometry);
  const Pose2D guess = MotionModel::predict(tracked_, d);
  // tracked_ is in the best particle's map frame (it restarts from that particle at
  // every step, and the best particle only changes at steps).
  // The prior's spread is that of the whole motion since the last step: odometry errors
  // accumulate as a random walk, so the step model applied to one scan's few centimetres
  // would be several times too confident; the prior only has to hold the directions the
  // scan cannot see.
  MatchPrior prior{guess, 0.0, 0.0};
  motion_.spread(decompose(tracked_at_step_, guess), prior.sigma_xy, prior.sigma_theta);
  const MatchResult m =
      matcher_.match(particles_[best_particle()].map, scan.match_points, guess, &prior);
  if (m.score >= options_.min_match_score) {
    tracked_ = m.pose;
    ++stats_.tracked;
  } else {
    tracked_ = guess;
    ++stats_.tracking_failures;
  }
}

void FastSlam::append_path(const Time& stamp, const Pose2D& since_step) {
  // Between steps a particle moves by the tracked motion from its pose at the last step.
  for (auto& p : particles_) {
    p.path = std::make_shared<const PathNode>(
        PathNode{{stamp, geometry::compose(p.pose, since_step)}, p.path});
  }
}

void FastSlam::step(const ProcessedScan& scan, const Pose2D& odometry) {
  ++stats_.steps;
  if (!last_step_odometry_) {
    // The first scan defines the map: every particle starts at the first odometry pose.
    for (auto& p : particles_) p.pose = odometry;
    workers_.run(particles_.size(), [&](std::size_t i) {
      Particle& p = particles_[i];
      std::vector<Point2D> ends(scan.ray_ends.size());
      for (std::size_t k = 0; k < ends.size(); ++k)
        ends[k] = geometry::transform(p.pose, scan.ray_ends[k]);
      p.map.insert_rays(geometry::transform(p.pose, scan.lidar_origin), ends, scan.hit);
    });
    return;
  }
  const OdometryDelta d = decompose(tracked_at_step_, odometry);
  std::fill(failed_.begin(), failed_.end(), 0);
  workers_.run(particles_.size(), [&](std::size_t i) { update_particle(i, scan, d); });
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    stats_.match_failures += failed_[i];
    stats_.match_evaluations += static_cast<uint64_t>(evaluations_[i]);
    score_sum_ += scores_[i];
    ++score_count_;
  }
  stats_.mean_match_score = score_sum_ / static_cast<double>(score_count_);
  maybe_resample();
}

namespace {

// A random stream per (seed, step, particle): the same results whatever thread runs it.
std::mt19937_64 particle_rng(uint64_t seed, uint64_t step, std::size_t particle) {
  uint64_t z = seed * 0x9e3779b97f4a7c15ULL + step * 0xbf58476d1ce4e5b9ULL +
               particle * 0x94d049bb133111ebULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return std::mt19937_64(z ^ (z >> 31));
}

}  // namespace

void FastSlam::update_particle(std::size_t i, const ProcessedScan& scan, const OdometryDelta& d) {
  Particle& p = particles_[i];
  std::mt19937_64 rng = particle_rng(options_.seed, stats_.steps, i);
  const Pose2D predicted = MotionModel::predict(p.pose, d);
  // The climb starts from a motion-model sample, not the noiseless prediction: particles
  // with the same history then settle in different local optima, which keeps the
  // hypotheses a loop closure needs (as GMapping does).
  const Pose2D start = options_.match_from_sample ? motion_.sample(p.pose, d, rng) : predicted;
  const MatchResult m = matcher_.match(p.map, scan.match_points, start);
  scores_[i] = m.score;
  evaluations_[i] = m.evaluations;
  if (m.score < options_.min_match_score) {
    // Nothing to match against (new ground, or lost): odometry alone.
    failed_[i] = 1;
    p.pose = motion_.sample(p.pose, d, rng);
    p.log_weight += matcher_.log_likelihood(p.map, scan.match_points, p.pose);
  } else {
    // Improved proposal: likelihood x motion prior on a 3x3x3 lattice around the match,
    // its mean and covariance, one sample from that Gaussian.
    double sxy = 0.0;
    double sth = 0.0;
    motion_.spread(d, sxy, sth);
    std::array<double, 27> logw{};
    std::array<Pose2D, 27> at{};
    std::size_t k = 0;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dt = -1; dt <= 1; ++dt, ++k) {
          at[k] = {m.pose.x + dx * options_.proposal_linear,
                   m.pose.y + dy * options_.proposal_linear,
                   m.pose.theta + dt * options_.proposal_angular};
          const double ex = (at[k].x - predicted.x) / sxy;
          const double ey = (at[k].y - predicted.y) / sxy;
          const double et = geometry::wrap_angle(at[k].theta - predicted.theta) / sth;
          logw[k] = matcher_.log_likelihood(p.map, scan.match_points, at[k]) -
                    0.5 * (ex * ex + ey * ey + et * et);
        }
      }
    }
    const double max = *std::max_element(logw.begin(), logw.end());
    double sum = 0.0;
    std::array<double, 3> mean{};
    for (k = 0; k < 27; ++k) {
      const double w = std::exp(logw[k] - max);
      sum += w;
      mean[0] += w * at[k].x;
      mean[1] += w * at[k].y;
      mean[2] += w * (at[k].theta - m.pose.theta);
    }
    for (auto& v : mean) v /= sum;
    double cov[3][3] = {};
    for (k = 0; k < 27; ++k) {
      const double w = std::exp(logw[k] - max) / sum;
      const double e[3] = {at[k].x - mean[0], at[k].y - mean[1],
                           at[k].theta - m.pose.theta - mean[2]};
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) cov[r][c] += w * e[r] * e[c];
      }
    }
    // Sample via Cholesky (cov is positive semi-definite; a tiny floor keeps it definite).
    for (int r = 0; r < 3; ++r) cov[r][r] += 1e-10;
    const double l00 = std::sqrt(cov[0][0]);
    const double l10 = cov[1][0] / l00;
    const double l20 = cov[2][0] / l00;
    const double l11 = std::sqrt(std::max(1e-12, cov[1][1] - l10 * l10));
    const double l21 = (cov[2][1] - l20 * l10) / l11;
    const double l22 = std::sqrt(std::max(1e-12, cov[2][2] - l20 * l20 - l21 * l21));
    std::normal_distribution<double> n01(0.0, 1.0);
    const double z0 = n01(rng);
    const double z1 = n01(rng);
    const double z2 = n01(rng);
    p.pose = {mean[0] + l00 * z0, mean[1] + l10 * z0 + l11 * z1,
              geometry::wrap_angle(m.pose.theta + mean[2] + l20 * z0 + l21 * z1 + l22 * z2)};
    p.log_weight += max + std::log(sum);
  }
  if (options_.use_sensor_maps && evidence_) {
    p.log_weight += options_.sensor_evidence_weight *
                    evidence_->log_likelihood(scan.match_points, p.pose, options_.matcher.z_random,
                                              options_.matcher.temperature);
  }
  std::vector<Point2D> ends(scan.ray_ends.size());
  for (std::size_t j = 0; j < ends.size(); ++j)
    ends[j] = geometry::transform(p.pose, scan.ray_ends[j]);
  p.map.insert_rays(geometry::transform(p.pose, scan.lidar_origin), ends, scan.hit);
}

void FastSlam::maybe_resample() {
  std::vector<double> logw(particles_.size());
  for (std::size_t i = 0; i < particles_.size(); ++i) logw[i] = particles_[i].log_weight;
  const std::vector<double> w = normalise_log_weights(logw);
  stats_.last_neff = effective_sample_size(w);
  // Keep log-weights bounded: subtract the max (relative weights are what matter).
  const double max = *std::max_element(logw.begin(), logw.end());
  for (auto& p : particles_) p.log_weight -= max;
  if (stats_.last_neff >= options_.resample_threshold * static_cast<double>(particles_.size()))
    return;
  ++stats_.resamplings;
  std::mt19937_64 rng = particle_rng(options_.seed ^ 0x5e5a, stats_.steps, 0);
  std::uniform_real_distribution<double> u(0.0, 1.0 / static_cast<double>(particles_.size()));
  const auto survivors = low_variance_resample(w, u(rng));
  std::vector<Particle> next;
  next.reserve(particles_.size());
  for (std::size_t idx : survivors) {
    next.push_back(particles_[idx]);  // copies tile and path pointers only
    next.back().log_weight = 0.0;
  }
  particles_ = std::move(next);
  // The heaviest particle before resampling stays the reported one: its first copy.
  const std::size_t heaviest =
      static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin());
  best_ = static_cast<std::size_t>(std::find(survivors.begin(), survivors.end(), heaviest) -
                                   survivors.begin());
}

std::size_t FastSlam::distinct_tiles() const {
  std::vector<const CowTiles<ParticleMap::LogOdds>*> occ;
  std::vector<const CowTiles<uint8_t>*> field;
  for (const auto& p : particles_) {
    occ.push_back(&p.map.occupancy_tiles());
    field.push_back(&p.map.field_tiles());
  }
  return CowTiles<ParticleMap::LogOdds>::distinct_tiles(occ) +
         CowTiles<uint8_t>::distinct_tiles(field);
}

}  // namespace sensornet::slam

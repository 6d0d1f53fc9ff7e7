#pragma once
// Grid FastSLAM: a Rao-Blackwellized particle filter in which each particle is a
// robot path and its own occupancy map (Montemerlo et al., "FastSLAM 2.0", IJCAI 2003,
// and Grisetti, Stachniss & Burgard, "Improved Techniques for Grid Mapping with
// Rao-Blackwellized Particle Filters", IEEE T-RO 2007). Per particle and filter step:
// scan matching against the particle's own map from the odometry prediction, then a
// pose sampled from a Gaussian fitted to likelihood x motion prior around the match
// (the improved proposal); the weight grows by that Gaussian's normaliser. Adaptive
// low-variance resampling when the effective sample size falls below a threshold.
// Maps share copy-on-write tiles, paths share an ancestry tree.
//
// Between filter steps every scan is tracked: matched against the best particle's map
// from the previous scan's tracked pose moved by odometry. Real wheel odometry is poor in
// heading (the Kümmerle et al. 2009 benchmark logs: ~20 % of each turn, ~5 deg per metre
// driven), so poses extrapolated by odometry over a step (0.5 m) are degrees off; the
// tracked motion replaces odometry both for the path between steps and as the motion a
// step predicts from, which keeps the particles' matches inside their basin.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/laser_scan.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/parallel/thread_pool.hpp"
#include "sensornet/slam/motion_model.hpp"
#include "sensornet/slam/particle_map.hpp"
#include "sensornet/slam/scan_matcher.hpp"
#include "sensornet/slam/scan_preprocess.hpp"
#include "sensornet/slam/sensor_evidence.hpp"

namespace sensornet::slam {

struct FastSlamOptions {
  int particles = 30;
  uint64_t seed = 1;
  double linear_update = 0.5;       // m of odometry travel that triggers a filter step
  double angular_update = 0.25;     // rad of odometry rotation that triggers a step
  double resample_threshold = 0.5;  // resample when Neff < this x particles
  double min_match_score = 0.15;    // mean field value below which matching failed
  double proposal_linear = 0.02;    // m: spacing of the likelihood samples around a match
  double proposal_angular = 0.01;   // rad
  bool use_sensor_maps = false;     // placed sensor maps also weigh the particles (live)
  double sensor_evidence_weight = 1.0;
  bool match_from_sample = false;  // start matches from a motion-model sample (GMapping)
  // match every scan between steps (see above); off by default until the replayed demo
  // agrees with its live run as before (ctest record.demo_replay: a corridor sensor moved
  // 65 mm between replay speeds with it on); the benchmark's raw logs want it on
  bool track_scans = false;
  unsigned threads = 0;  // 0: one per hardware thread
  MapModel map;
  MatcherOptions matcher;
  MotionNoise motion;
  PreprocessOptions scan;
  void validate() const;
};

struct FastSlamStats {
  uint64_t scans = 0;
  uint64_t steps = 0;
  uint64_t resamplings = 0;
  uint64_t match_failures = 0;     // particle updates that fell back to odometry sampling
  uint64_t tracked = 0;            // scans between steps placed by matching
  uint64_t tracking_failures = 0;  // ... placed by odometry (match score too low)
  uint64_t match_evaluations = 0;
  double mean_match_score = 0.0;  // over all particle updates of the run
  double last_neff = 0.0;
};

class FastSlam {
 public:
  explicit FastSlam(const FastSlamOptions& options);
  ~FastSlam();

  // One scan and the robot's odometry pose at its time. `odometry_at` (optional)
  // gives odometry at any time within the scan, for motion-distortion correction.
  void add_scan(const LaserScan& scan, const Pose2D& odometry,
                const std::function<Pose2D(double)>& odometry_at = {});

  // Called after every scan is placed, with the robot's motion from the previous scan
  // along the best particle's own path (zero for the first scan) and the scan as the
  // filter used it: what a back end (robot_node/backend) builds its graph from.
  using ScanObserver =
      std::function<void(const Time& stamp, const Pose2D& motion, const ProcessedScan& scan)>;
  void set_scan_observer(ScanObserver observer) { observer_ = std::move(observer); }

  // Sensor maps placed at their estimated poses; used when options.use_sensor_maps.
  // Replaces the previous set (nullptr: none).
  void set_sensor_evidence(std::shared_ptr<const SensorEvidence> evidence) {
    evidence_ = std::move(evidence);
  }

  // The best particle's current pose and whole path (one pose per scan).
  Pose2D pose() const;
  std::vector<TimedPose2D> trajectory() const;
  OccupancyGrid map() const;
  const FastSlamStats& stats() const { return stats_; }
  std::size_t best_particle() const;
  // Tiles (occupancy and field) held by all particles together: the real map memory.
  std::size_t distinct_tiles() const;
  const FastSlamOptions& options() const { return options_; }

 private:
  struct PathNode;
  struct Particle;
  void step(const ProcessedScan& scan, const Pose2D& odometry);
  void update_particle(std::size_t i, const ProcessedScan& scan, const OdometryDelta& d);
  void append_path(const Time& stamp, const Pose2D& since_step);
  void track(const ProcessedScan& scan, const Pose2D& odometry);
  void place(const LaserScan& scan, const Pose2D& odometry, std::optional<ProcessedScan>& processed,
             const std::function<Pose2D(double)>& odometry_at);
  void maybe_resample();

  FastSlamOptions options_;
  ScanMatcher matcher_;
  MotionModel motion_;
  parallel::ThreadPool workers_;
  std::vector<Particle> particles_;
  std::optional<Pose2D> last_step_odometry_;
  // Tracking: the motion input of the filter, in a frame of its own. `tracked_` is the
  // tracked pose of the latest scan, `tracked_at_step_` that at the last step (then also
  // the best particle's pose).
  Pose2D last_scan_odometry_;
  Pose2D tracked_;
  Pose2D tracked_at_step_;
  FastSlamStats stats_;
  std::vector<uint8_t> failed_;   // per particle, this step
  std::vector<double> scores_;    // per particle, this step
  std::vector<int> evaluations_;  // per particle, this step
  double score_sum_ = 0.0;
  uint64_t score_count_ = 0;
  std::size_t best_ = 0;  // reported particle when weights tie (after resampling)
  std::shared_ptr<const SensorEvidence> evidence_;
  ScanObserver observer_;
};

}  // namespace sensornet::slam

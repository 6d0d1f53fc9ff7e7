#include "sensornet/robot_node/slam_pipeline.hpp"
#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::robot_node {

SlamPipeline::SlamPipeline(const slam::FastSlamOptions& front, const BackendSection& back)
    : front_(front),
      input_(back.input),
      run_front_end_(!back.enabled || back.input == BackendInput::kFrontEnd || back.run_front_end),
      preprocess_(front.scan) {
  if (!back.enabled) return;
  back_ = std::make_unique<backend::SubmapBackend>(back.options);
  if (!run_front_end_) return;
  front_.set_scan_observer(
      [this](const Time& stamp, const Pose2D& motion, const slam::ProcessedScan& scan) {
        // The first scan's "motion" is its pose: the back end starts where the front end does.
        Pose2D m = motion;
        if (back_->stats().scans == 0) {
          m = front_.pose();
        } else if (input_ == BackendInput::kOdometry) {
          m = geometry::between(prev_odometry_, odometry_);
        }
        back_->add_scan({stamp, m, scan.ray_ends, scan.hit, scan.lidar_origin});
      });
}

SlamPipeline::~SlamPipeline() = default;

void SlamPipeline::add_scan(const LaserScan& scan, const Pose2D& odometry,
                            const std::function<Pose2D(double)>& odometry_at) {
  const uint64_t steps = front_.stats().steps;
  ++scans_;
  prev_odometry_ = odometry_;
  odometry_ = odometry;
  if (run_front_end_) {
    front_.add_scan(scan, odometry, odometry_at);
  } else {
    // The back end alone on the odometry: it starts at the first scan's odometry pose, where
    // the front end would start its particles.
    const Pose2D motion =
        back_->scans() == 0 ? odometry : geometry::between(prev_odometry_, odometry);
    const slam::ProcessedScan p = slam::preprocess(scan, preprocess_, odometry_at);
    back_->add_scan({scan.header.stamp, motion, p.ray_ends, p.hit, p.lidar_origin});
  }
  if (!back_) {
    if (front_.stats().steps != steps) ++revision_;
    return;
  }
  // Without the front end's steps, a new graph node (every node_travel of path, as a filter
  // step is every linear_update), a new submap or an applied solve marks a new answer for
  // the live node to publish; a robot standing still publishes nothing new.
  const backend::BackendStats b = back_->stats();
  if (b.optimizations != last_optimizations_ || b.submaps != last_submaps_ ||
      b.nodes != last_nodes_ || (run_front_end_ && front_.stats().steps != steps)) {
    ++revision_;
  }
  last_optimizations_ = b.optimizations;
  last_submaps_ = b.submaps;
  last_nodes_ = b.nodes;
}

void SlamPipeline::finish() {
  if (!back_) return;
  back_->finish();
  ++revision_;
}

Pose2D SlamPipeline::pose() const {
  if (!back_) return front_.pose();
  return back_->scans() == 0 ? front_.pose() : back_->latest_pose();
}

std::vector<TimedPose2D> SlamPipeline::trajectory() const {
  return back_ ? back_->trajectory() : front_.trajectory();
}

OccupancyGrid SlamPipeline::map() const { return back_ ? back_->map() : front_.map(); }

OccupancyGrid SlamPipeline::live_map() const { return back_ ? back_->live_map() : front_.map(); }

uint64_t SlamPipeline::revision() const { return revision_; }

slam::FastSlamStats SlamPipeline::stats() const {
  slam::FastSlamStats s = front_.stats();
  s.scans = scans_;
  return s;
}

}  // namespace sensornet::robot_node

#include "sensornet/robot_node/slam_pipeline.hpp"
#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::robot_node {

SlamPipeline::SlamPipeline(const slam::FastSlamOptions& front, const BackendSection& back)
    : front_(front), input_(back.input) {
  if (!back.enabled) return;
  back_ = std::make_unique<backend::SubmapBackend>(back.options);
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
  prev_odometry_ = odometry_;
  odometry_ = odometry;
  front_.add_scan(scan, odometry, odometry_at);
  if (!back_) {
    if (front_.stats().steps != steps) ++revision_;
    return;
  }
  const std::size_t optimizations = back_->stats().optimizations;
  if (optimizations != last_optimizations_ || front_.stats().steps != steps) ++revision_;
  last_optimizations_ = optimizations;
}

void SlamPipeline::finish() {
  if (!back_) return;
  back_->finish();
  ++revision_;
}

Pose2D SlamPipeline::pose() const {
  if (!back_) return front_.pose();
  const auto path = back_->trajectory();
  return path.empty() ? front_.pose() : path.back().pose;
}

std::vector<TimedPose2D> SlamPipeline::trajectory() const {
  return back_ ? back_->trajectory() : front_.trajectory();
}

OccupancyGrid SlamPipeline::map() const { return back_ ? back_->map() : front_.map(); }

uint64_t SlamPipeline::revision() const { return revision_; }

}  // namespace sensornet::robot_node

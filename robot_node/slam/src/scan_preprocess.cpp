#include "sensornet/slam/scan_preprocess.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::slam {

void PreprocessOptions::validate() const {
  if (!(range_cutoff > 0.0)) throw std::invalid_argument("slam.scan.range_cutoff must be > 0");
  if (!(range_min >= 0.0 && range_min < range_cutoff)) {
    throw std::invalid_argument("slam.scan.range_min must be in [0, range_cutoff)");
  }
  if (match_decimation < 1) throw std::invalid_argument("slam.scan.match_decimation must be >= 1");
}

ProcessedScan preprocess(const LaserScan& scan, const PreprocessOptions& options,
                         const std::function<Pose2D(double)>& odometry_at) {
  ProcessedScan out;
  out.lidar_origin = {options.mounting.x, options.mounting.y};
  const bool correct = options.correct_motion && odometry_at && scan.time_increment > 0.0F;
  Pose2D start_inverse;
  if (correct) {
    start_inverse = geometry::inverse(odometry_at(scan.header.stamp.seconds()));
    out.motion_corrected = true;
  }
  const double t0 = scan.header.stamp.seconds();
  const double range_max =
      scan.range_max > 0.0F ? double{scan.range_max} : std::numeric_limits<double>::infinity();
  const double range_min = std::max(options.range_min, double{scan.range_min});
  uint32_t returns = 0;
  out.ray_ends.reserve(scan.ranges.size());
  out.hit.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < range_min || r >= range_max) {
      ++out.invalid_beams;  // NaN, inf, too close, no return: no information used
      continue;
    }
    const bool cropped = r > options.range_cutoff;
    out.cropped_beams += cropped;
    const double len = cropped ? options.range_cutoff : r;
    const double a = double{scan.angle_min} + static_cast<double>(i) * double{scan.angle_increment};
    Point2D p = geometry::transform(options.mounting, {len * std::cos(a), len * std::sin(a)});
    if (correct) {
      // Where the robot was when this beam fired, seen from where it was at the first.
      // Rays still start at the lidar's position at the scan start (an approximation).
      const Pose2D motion = geometry::compose(
          start_inverse, odometry_at(t0 + static_cast<double>(i) * double{scan.time_increment}));
      p = geometry::transform(motion, p);
    }
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      // An angle (angle_min, angle_increment) or a motion (time_increment) that is not finite:
      // the point would poison the map and the matcher's cell arithmetic (found by fuzzing,
      // tests/fuzz/crashes/robot_core/).
      ++out.invalid_beams;
      continue;
    }
    out.ray_ends.push_back(p);
    out.hit.push_back(cropped ? 0 : 1);
    if (!cropped && returns++ % static_cast<uint32_t>(options.match_decimation) == 0) {
      out.match_points.push_back(p);
    }
  }
  return out;
}

}  // namespace sensornet::slam

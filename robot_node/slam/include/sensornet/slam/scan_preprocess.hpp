#pragma once
// Turns a LaserScan into what the filter uses: rays for the map update and points
// for matching, after range cutoff, invalid-beam removal, optional decimation and
// motion-distortion correction (each beam re-expressed in the robot frame at the
// scan's first beam, from odometry interpolated at the beam's time).

#include <cstdint>
#include <functional>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/laser_scan.hpp"

namespace sensornet::slam {

struct PreprocessOptions {
  double range_cutoff = 15.0;  // m: returns beyond are cropped (free space only, no hit)
  double range_min = 0.05;     // m: closer returns are ignored (robot body, dust)
  int match_decimation = 2;    // every n-th valid return is used for matching
  bool correct_motion = true;  // when the scan has a time_increment and odometry is given
  Pose2D mounting;             // lidar pose in the robot frame
  void validate() const;
};

struct ProcessedScan {
  std::vector<Point2D> ray_ends;      // robot frame, one per usable beam
  std::vector<uint8_t> hit;           // the ray ended on an obstacle
  std::vector<Point2D> match_points;  // robot frame, returns only (decimated)
  Point2D lidar_origin;               // robot frame
  uint32_t invalid_beams = 0;
  uint32_t cropped_beams = 0;
  bool motion_corrected = false;
};

// `odometry_at(t)` (seconds) gives the robot's odometry pose at a time within the
// scan; leave it empty when unknown.
ProcessedScan preprocess(const LaserScan& scan, const PreprocessOptions& options,
                         const std::function<Pose2D(double)>& odometry_at = {});

}  // namespace sensornet::slam

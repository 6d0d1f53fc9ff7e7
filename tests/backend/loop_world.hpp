#pragma once
// A drive around the rooms-loop building (common/worlds) with exact ray ends (common/sim's
// exact ray casting) and motions with a heading bias, for the back end's tests.

#include <vector>

#include "sensornet/backend/submap_backend.hpp"

namespace sensornet::backend::testing {

struct LoopDrive {
  std::vector<Pose2D> truth;           // robot poses, world frame
  std::vector<FrontEndScan> scans;     // motions carry the drift
  std::vector<Pose2D> dead_reckoning;  // the motions chained from truth[0]
};

// Once around the loop (23.4 m) and 4 m beyond the start, 0.1 m and turn_step rad steps; each
// motion's heading gets bias_per_metre * its translation + turn_scale_error * its turn added
// (a gyro's bias and scale error).
LoopDrive drive_loop(double bias_per_metre, double turn_scale_error, double turn_step = 0.1);

}  // namespace sensornet::backend::testing

#pragma once
// fusion_server's persisted state: DIR/state.yaml (one entry per sensor: state, pose,
// covariance, scores, lock time, guess) and DIR/maps/<id>.yaml + .pgm (the map each sensor
// is joined with, ROS map_server format). Written to temporary names and renamed, so a
// crash mid-write leaves the previous state whole. A restarted server resumes from it:
// locked sensors are published and joined before they are heard from again.

#include <filesystem>
#include <vector>

#include "sensornet/fusion/fusion_core.hpp"

namespace sensornet::fusion {

void save_state(const std::filesystem::path& dir,
                const std::vector<FusionCore::Persisted>& sensors);
// Empty when DIR has no state.yaml. Throws std::runtime_error naming the file and the
// entry for a damaged state (a missing map file, a bad value).
std::vector<FusionCore::Persisted> load_state(const std::filesystem::path& dir);

}  // namespace sensornet::fusion

#pragma once

#include <string>
#include <string_view>

#include "sensornet/messages/common.hpp"

namespace sensornet {

enum class RegistrationState { kUnregistered, kSearching, kLocked, kDisplaced };

std::string_view to_string(RegistrationState state);

struct SensorPoseEstimate {
  Header header;
  std::string sensor_id;
  Pose2DWithCovariance pose;
  double fit_score = 0.0;
  double overlap = 0.0;
  RegistrationState state = RegistrationState::kUnregistered;
  std::string reason;  // why it is in this state (the last transition or try)
  bool operator==(const SensorPoseEstimate&) const = default;
};

}  // namespace sensornet

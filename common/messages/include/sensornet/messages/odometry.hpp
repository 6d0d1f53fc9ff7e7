#pragma once

#include <string>

#include "sensornet/messages/common.hpp"

namespace sensornet {

struct Odometry {
  Header header;
  std::string robot_id;
  Pose2DWithCovariance pose;
  Twist2D twist;
  bool operator==(const Odometry&) const = default;
};

}  // namespace sensornet

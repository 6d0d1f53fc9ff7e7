#pragma once

#include <string>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet {

struct RobotPose {
  Header header;
  std::string robot_id;
  Pose2DWithCovariance pose;
  bool operator==(const RobotPose&) const = default;
};

struct Trajectory {
  Header header;
  std::string robot_id;
  std::vector<TimedPose2D> poses;
  bool operator==(const Trajectory&) const = default;
};

}  // namespace sensornet

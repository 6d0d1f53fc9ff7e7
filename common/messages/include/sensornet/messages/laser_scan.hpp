#pragma once

#include <string>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet {

// One lidar sweep (idl/LaserScan.idl). Beam i points at angle_min + i * angle_increment.
struct LaserScan {
  Header header;
  std::string sensor_id;
  float angle_min = 0.0F;
  float angle_increment = 0.0F;
  float time_increment = 0.0F;
  float scan_time = 0.0F;
  float range_min = 0.0F;
  float range_max = 0.0F;
  std::vector<float> ranges;
  std::vector<float> intensities;
  bool operator==(const LaserScan&) const = default;
};

}  // namespace sensornet

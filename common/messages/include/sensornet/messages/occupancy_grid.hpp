#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet {

// ROS layout (idl/OccupancyGrid.idl): row-major from cell (0,0), origin at the
// lower-left corner of cell (0,0), 0 free .. 100 occupied, -1 unknown.
struct OccupancyGrid {
  static constexpr int8_t kUnknown = -1;
  static constexpr int8_t kFree = 0;
  static constexpr int8_t kOccupied = 100;

  Header header;
  std::string map_id;
  double resolution = 0.0;
  uint32_t width = 0;
  uint32_t height = 0;
  Pose2D origin;
  std::vector<int8_t> data;
  bool operator==(const OccupancyGrid&) const = default;
};

}  // namespace sensornet

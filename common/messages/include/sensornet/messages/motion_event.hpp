#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet {

// Points in the sensor's own frame that fell in cells its map holds as free.
struct MotionEvent {
  Header header;
  std::string sensor_id;
  uint32_t point_count = 0;
  Point2D region_min;
  Point2D region_max;
  Point2D centroid;
  std::vector<Point2D> points;
  bool operator==(const MotionEvent&) const = default;
};

}  // namespace sensornet

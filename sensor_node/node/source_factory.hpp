#pragma once
// Builds the lidar source a sensor_node config names: a Hokuyo on a serial device,
// a simulated lidar in a world, or a CARMEN log.

#include <memory>

#include "sensornet/lidar/lidar_source.hpp"
#include "sensornet/sensor_node/sensor_node_options.hpp"

namespace sensornet::sensor_node {

// Throws std::runtime_error naming the source and what failed (device, world file).
std::unique_ptr<lidar::LidarSource> make_source(const SensorNodeOptions& options);

}  // namespace sensornet::sensor_node

#pragma once
// The global map as users open it: DIR/<stem>.yaml + .pgm (ROS map_server) and
// DIR/<stem>.png with every sensor that has a pose drawn at it (locked ones labelled by
// id, the others with their state).

#include <filesystem>
#include <map>
#include <string>

#include "sensornet/fusion/fusion_core.hpp"

namespace sensornet::fusion {

void write_global_map_files(const std::filesystem::path& dir, const OccupancyGrid& global,
                            const std::map<std::string, SensorRecord>& sensors,
                            const std::string& stem = "global");

}  // namespace sensornet::fusion

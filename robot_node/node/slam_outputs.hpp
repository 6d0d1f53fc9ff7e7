#pragma once
// The files both offline modes write from FastSLAM's result: DIR/trajectory.txt (stamp x y
// theta per scan, the best particle's path) and DIR/map.pgm + map.yaml + map.png, and the
// FastSLAM figures of their stats.json.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "sensornet/slam/fastslam.hpp"

namespace sensornet::robot_node {

void write_slam_outputs(const std::filesystem::path& out_dir, const slam::FastSlam& slam,
                        const std::string& map_id);

// FastSLAM's counters and the number of distinct map tiles, as stats.json keys.
void add_slam_stats(nlohmann::json& j, const slam::FastSlam& slam);

}  // namespace sensornet::robot_node

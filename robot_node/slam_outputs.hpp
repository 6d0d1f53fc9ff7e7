#pragma once
// The files both offline modes write from FastSLAM's result: DIR/trajectory.txt (stamp x y
// theta per scan, the best particle's path) and DIR/map.pgm + map.yaml + map.png.

#include <filesystem>
#include <string>

#include "fastslam.hpp"

namespace sensornet::robot_node {

void write_slam_outputs(const std::filesystem::path& out_dir, const slam::FastSlam& slam,
                        const std::string& map_id);

}  // namespace sensornet::robot_node

#pragma once
// The files both offline modes write from the SLAM result: DIR/trajectory.txt (stamp x y
// theta per scan: the back end's optimised path, or the best particle's without it),
// DIR/frontend_trajectory.txt (the best particle's path, when the
// particle filter ran alongside a back end),
// DIR/map.pgm + map.yaml + map.png, and the SLAM figures of their stats.json.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "sensornet/robot_node/slam_pipeline.hpp"

namespace sensornet::robot_node {

void write_slam_outputs(const std::filesystem::path& out_dir, const SlamPipeline& slam,
                        const std::string& map_id);

// FastSLAM's counters and the number of distinct map tiles, and the back end's counters
// (under "backend"), as stats.json keys. `timings`: also the back end's wall times
// (not for outputs that must be the same bytes run after run).
void add_slam_stats(nlohmann::json& j, const SlamPipeline& slam, bool timings);

// With the back end on: what the live node would put on the wire for map joining at the end
// of the run: the RobotGraph (graph_nodes, graph_edges, graph_message_bytes: its CDR bytes)
// and the finished submaps on robot/submap (submap_messages, their median and largest CDR
// bytes). Renders every submap's grid: for the CARMEN runs' reports, not the recordings'.
void add_wire_sizes(nlohmann::json& j, const SlamPipeline& slam, const std::string& robot_id);

}  // namespace sensornet::robot_node

#include "slam_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "sensornet/io/atomic_file.hpp"
#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mapping/map_render.hpp"
#include "sensornet/messages/cdr.hpp"
#include "sensornet/pose_graph/g2o_file.hpp"
#include "sensornet/pose_graph/graph_message.hpp"

namespace sensornet::robot_node {

namespace {

void write_trajectory(const std::filesystem::path& file, const std::vector<TimedPose2D>& path) {
  std::string text;
  // Stamps to the microsecond whatever their size (Unix times need 16 digits), poses to
  // 0.1 um and 1 urad.
  for (const auto& p : path) {
    text += fmt::format("{:.6f} {:.7f} {:.7f} {:.7f}\n", p.stamp.seconds(), p.pose.x, p.pose.y,
                        p.pose.theta);
  }
  io::write_file(file, text);
}

}  // namespace

void write_slam_outputs(const std::filesystem::path& out_dir, const SlamPipeline& slam,
                        const std::string& map_id) {
  std::filesystem::create_directories(out_dir);
  write_trajectory(out_dir / "trajectory.txt", slam.trajectory());
  if (slam.back_end() != nullptr && slam.front_end_running()) {
    write_trajectory(out_dir / "frontend_trajectory.txt", slam.front_end().trajectory());
  }
  if (const backend::SubmapBackend* back = slam.back_end()) {
    // The back end's pose graph, for g2o's tools and for joining it with the sensors.
    io::write_file(out_dir / "graph.g2o",
                   [&](std::ostream& out) { pose_graph::write_g2o(back->graph(), out); });
  }
  OccupancyGrid map = slam.map();
  map.map_id = map_id;
  map.header.frame_id = "map";
  mapping::save_map(map, out_dir / "map.yaml");
  mapping::render_map_png(map, out_dir / "map.png");
}

void add_slam_stats(nlohmann::json& j, const SlamPipeline& pipeline, bool timings) {
  const slam::FastSlam& slam = pipeline.front_end();
  const slam::FastSlamStats stats = pipeline.stats();
  j["scans"] = stats.scans;
  j["steps"] = stats.steps;
  j["resamplings"] = stats.resamplings;
  j["match_failures"] = stats.match_failures;
  j["tracked"] = stats.tracked;
  j["tracking_failures"] = stats.tracking_failures;
  j["match_evaluations"] = stats.match_evaluations;
  j["last_neff"] = stats.last_neff;
  j["mean_match_score"] = stats.mean_match_score;
  j["distinct_tiles"] = slam.distinct_tiles();
  j["front_end_running"] = pipeline.front_end_running();
  if (const auto* back = pipeline.back_end()) {
    const backend::BackendStats b = back->stats();
    nlohmann::json& k = j["backend"];
    k["submaps"] = b.submaps;
    k["nodes"] = b.nodes;
    k["local_matches_used"] = b.local_matches_used;
    k["local_heading_switches"] = b.local_heading_switches;
    k["local_searches"] = b.local_searches;
    k["map_renders"] = b.map_renders;
    k["local_search_switches"] = b.local_search_switches;
    k["closure_searches"] = b.closure_searches;
    k["closures_accepted"] = b.closures_accepted;
    k["closures_ambiguous"] = b.closures_ambiguous;
    k["closures_unrefined"] = b.closures_unrefined;
    k["closures_widened"] = b.closures_widened;
    k["closures_outliers"] = b.closures_outliers;
    k["searchers_rebuilt"] = b.searchers_rebuilt;
    k["searcher_mb_peak"] = static_cast<double>(b.searcher_bytes_peak) / (1024.0 * 1024.0);
    k["optimizations"] = b.optimizations;
    k["optimizer_iterations"] = b.optimizer_iterations;
    if (timings) {
      k["optimization_seconds"] = b.optimization_seconds;
      k["search_seconds"] = b.search_seconds;
    }
  }
}

void add_wire_sizes(nlohmann::json& j, const SlamPipeline& slam, const std::string& robot_id) {
  const backend::SubmapBackend* back = slam.back_end();
  if (back == nullptr) return;
  const std::size_t finished = back->finished_submap_count();
  std::vector<uint32_t> submap_nodes;
  std::vector<std::size_t> submap_bytes;
  for (std::size_t i = 0; i < finished; ++i) {
    submap_nodes.push_back(back->submap_node(i));
    OccupancyGrid g = back->submap_grid(i);
    g.map_id = robot_id + "/submap/" + std::to_string(submap_nodes.back());
    g.header.frame_id = g.map_id;
    submap_bytes.push_back(cdr::encode(g).size());
  }
  RobotGraph graph = pose_graph::to_message(back->graph(), std::move(submap_nodes));
  graph.header.frame_id = "map";
  graph.robot_id = robot_id;
  j["graph_nodes"] = graph.nodes.size();
  j["graph_edges"] = graph.edges.size();
  j["graph_message_bytes"] = cdr::encode(graph).size();
  j["submap_messages"] = submap_bytes.size();
  std::sort(submap_bytes.begin(), submap_bytes.end());
  j["submap_message_bytes_median"] =
      submap_bytes.empty() ? 0 : submap_bytes[submap_bytes.size() / 2];
  j["submap_message_bytes_max"] = submap_bytes.empty() ? 0 : submap_bytes.back();
}

}  // namespace sensornet::robot_node

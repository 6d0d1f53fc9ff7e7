#include "sensornet/fusion/map_joining.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <utility>

#include <Eigen/Core>

namespace sensornet::fusion {

void MapJoiningOptions::validate() const {
  auto fail = [](const char* f, const char* w) {
    throw std::invalid_argument(std::string("MapJoiningOptions.") + f + ": " + w);
  };
  if (!(min_period >= 0.0)) fail("min_period", "must be >= 0");
  if (!(submap_weight > 0.0 && submap_weight <= 1.0)) fail("submap_weight", "must be in (0, 1]");
  graph.validate();
}

pose_graph::PoseGraph graph_from_message(const RobotGraph& graph) {
  pose_graph::PoseGraph g;
  for (const GraphNode& n : graph.nodes) g.add_node(n.pose, n.kind, n.fixed);
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& e = graph.edges[k];
    if (e.from >= graph.nodes.size() || e.to >= graph.nodes.size()) {
      throw std::invalid_argument("robot graph: edge " + std::to_string(k) + " joins node " +
                                  std::to_string(std::max(e.from, e.to)) + " of " +
                                  std::to_string(graph.nodes.size()));
    }
    Eigen::Matrix3d info;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) info(r, c) = e.information[static_cast<std::size_t>(3 * r + c)];
    pose_graph::Loss loss;
    switch (e.loss) {
      case 0: loss = pose_graph::Loss::none(); break;
      case 1: loss = pose_graph::Loss::huber(e.loss_scale); break;
      case 2: loss = pose_graph::Loss::cauchy(e.loss_scale); break;
      default:
        throw std::invalid_argument("robot graph: edge " + std::to_string(k) + " has loss kind " +
                                    std::to_string(e.loss));
    }
    const pose_graph::EdgeId id = g.add_edge(e.from, e.to, e.measured, info, loss);
    if (!e.active) g.set_edge_active(id, false);
  }
  for (const uint32_t n : graph.submap_nodes) {
    if (n >= graph.nodes.size()) {
      throw std::invalid_argument("robot graph: submap node " + std::to_string(n) + " of " +
                                  std::to_string(graph.nodes.size()));
    }
  }
  return g;
}

std::optional<uint32_t> submap_node_of(const std::string& map_id, const std::string& robot_id) {
  const std::string prefix = robot_id + "/submap/";
  if (map_id.size() <= prefix.size() || map_id.compare(0, prefix.size(), prefix) != 0) {
    return std::nullopt;
  }
  uint32_t node = 0;
  const char* first = map_id.data() + prefix.size();
  const char* last = map_id.data() + map_id.size();
  const auto [end, ec] = std::from_chars(first, last, node);
  if (ec != std::errc{} || end != last) return std::nullopt;
  return node;
}

MapJoining::MapJoining(const MapJoiningOptions& options, std::string robot_id)
    : options_((options.validate(), options)),
      robot_id_(std::move(robot_id)),
      joint_(options.graph) {}

void MapJoining::on_graph(const RobotGraph& graph) {
  if (graph_ && graph.revision <= graph_->revision) return;
  pose_graph_ = graph_from_message(graph);  // throws before anything is replaced
  graph_ = graph;
}

bool MapJoining::on_submap(const OccupancyGrid& grid) {
  const auto node = submap_node_of(grid.map_id, robot_id_);
  if (!node) return false;
  submaps_[*node] = std::make_shared<const OccupancyGrid>(grid);
  return true;
}

bool MapJoining::ready() const {
  if (!graph_ || graph_->submap_nodes.empty()) return false;
  return std::all_of(graph_->submap_nodes.begin(), graph_->submap_nodes.end(),
                     [&](uint32_t n) { return submaps_.count(n) != 0; });
}

bool MapJoining::due(double now, const std::vector<std::string>& locked) const {
  if (!options_.enabled || !ready()) return false;
  if (solves_ > 0 && now - last_solve_ < options_.min_period) return false;
  return solves_ == 0 || graph_->revision != solved_revision_ || locked != solved_locked_;
}

JoinedMaps MapJoining::solve(double now, const std::vector<JointSensor>& sensors) {
  if (!ready()) throw std::invalid_argument("MapJoining::solve: no graph with all its submaps");
  std::vector<JointSubmap> submaps;
  std::vector<PlacedMap> placed;
  submaps.reserve(graph_->submap_nodes.size());
  for (const uint32_t n : graph_->submap_nodes) submaps.push_back({n, submaps_.at(n)});
  const JointResult r = joint_.solve(*pose_graph_, submaps, sensors);
  for (const JointSubmap& s : submaps) {
    placed.push_back({s.grid.get(), r.node_poses.at(s.node), options_.submap_weight});
  }
  JoinedMaps out;
  out.revision = graph_->revision;
  out.sensors = r.sensors;
  out.sensor_edges = r.sensor_edges;
  out.submaps = submaps.size();
  out.robot_map = join_submaps(placed, submaps_.at(graph_->submap_nodes.front())->resolution);
  out.robot_map.map_id = robot_id_;
  out.robot_map.header.frame_id = graph_->header.frame_id;

  last_solve_ = now;
  solved_revision_ = graph_->revision;
  solved_locked_.clear();
  for (const JointSensor& s : sensors) solved_locked_.push_back(s.id);
  ++solves_;
  return out;
}

}  // namespace sensornet::fusion

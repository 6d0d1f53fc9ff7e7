#include "sensornet/fusion/map_joining.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <stdexcept>
#include <utility>

#include "sensornet/pose_graph/graph_message.hpp"

namespace sensornet::fusion {

void MapJoiningOptions::validate() const {
  auto fail = [](const char* f, const char* w) {
    throw std::invalid_argument(std::string("MapJoiningOptions.") + f + ": " + w);
  };
  if (!(min_period >= 0.0)) fail("min_period", "must be >= 0");
  if (!(submap_weight > 0.0 && submap_weight <= 1.0)) fail("submap_weight", "must be in (0, 1]");
  graph.validate();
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
  if (graph_ && (graph.revision < graph_->revision ||
                 (graph.revision == graph_->revision &&
                  graph.submap_nodes.size() <= graph_->submap_nodes.size()))) {
    return;
  }
  for (const uint32_t n : graph.submap_nodes) {
    if (n >= graph.nodes.size()) {
      throw std::invalid_argument("robot graph: submap node " + std::to_string(n) + " of " +
                                  std::to_string(graph.nodes.size()));
    }
  }
  pose_graph::PoseGraph g = pose_graph::from_message(graph);  // throws before anything changes
  pose_graph_ = std::move(g);
  graph_ = graph;
  ++graphs_;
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

std::size_t MapJoining::missing_submaps() const {
  if (!graph_) return 0;
  return static_cast<std::size_t>(
      std::count_if(graph_->submap_nodes.begin(), graph_->submap_nodes.end(),
                    [&](uint32_t n) { return submaps_.count(n) == 0; }));
}

bool MapJoining::due(double now, const std::vector<std::string>& locked) const {
  if (!options_.enabled || !ready()) return false;
  if (tries_ > 0 && now - last_solve_ < options_.min_period) return false;
  return tries_ == 0 || graphs_ != solved_graphs_ || locked != solved_locked_;
}

MapJoining::Task MapJoining::task_of(double now, const std::vector<JointSensor>& sensors) {
  if (!ready()) throw std::invalid_argument("MapJoining::solve: no graph with all its submaps");
  // Counted as tried before it runs: a solve that throws is not tried again on every tick,
  // only for a new graph or another set of locks.
  ++tries_;
  last_solve_ = now;
  solved_graphs_ = graphs_;
  solved_locked_.clear();
  for (const JointSensor& s : sensors) solved_locked_.push_back(s.id);
  Task t{*graph_, *pose_graph_, {}, sensors, {}};
  t.submaps.reserve(graph_->submap_nodes.size());
  for (const uint32_t n : graph_->submap_nodes) t.submaps.push_back({n, submaps_.at(n)});
  return t;
}

JoinedMaps MapJoining::run(const Task& task) {
  const auto t0 = std::chrono::steady_clock::now();
  const JointResult r = joint_.solve(task.pose_graph, task.submaps, task.sensors);
  std::vector<PlacedMap> placed;
  for (const JointSubmap& s : task.submaps) {
    placed.push_back({s.grid.get(), r.node_poses.at(s.node), options_.submap_weight});
  }
  JoinedMaps out;
  out.revision = task.graph.revision;
  out.sensors = r.sensors;
  out.sensor_edges = r.sensor_edges;
  out.matches_tried = r.matches_tried;
  out.submaps = task.submaps.size();
  out.robot_map = join_submaps(placed, task.submaps.front().grid->resolution);
  out.robot_map.map_id = robot_id_;
  out.robot_map.header.frame_id = task.graph.header.frame_id;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

JoinedMaps MapJoining::solve(double now, const std::vector<JointSensor>& sensors) {
  if (running()) throw std::logic_error("MapJoining::solve: a started solve is running");
  JoinedMaps out = run(task_of(now, sensors));
  ++solves_;
  return out;
}

bool MapJoining::start(double now, const std::vector<JointSensor>& sensors) {
  if (running() || !ready()) return false;
  auto task = std::make_shared<Task>(task_of(now, sensors));
  // The sensors' maps live in the caller's registrations, which go on changing.
  task->local_maps.reserve(task->sensors.size());
  for (JointSensor& s : task->sensors) {
    if (s.local_map == nullptr) continue;  // JointGraph names it when it runs
    s.local_map = &task->local_maps.emplace_back(*s.local_map);
  }
  task_ = std::async(std::launch::async, [this, task] { return run(*task); });
  return true;
}

std::optional<JoinedMaps> MapJoining::poll(bool wait) {
  if (!task_.valid()) return std::nullopt;
  if (!wait && task_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
    return std::nullopt;
  }
  std::future<JoinedMaps> done = std::move(task_);
  JoinedMaps out = done.get();  // rethrows; task_ is already free for the next start
  ++solves_;
  return out;
}

}  // namespace sensornet::fusion

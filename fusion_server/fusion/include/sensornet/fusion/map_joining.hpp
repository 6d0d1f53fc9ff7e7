#pragma once
// Map joining in fusion_server (issue 13 part 3): the robot's pose graph and finished submaps
// as robot_node publishes them (RobotGraph on sensornet/robot/graph, one OccupancyGrid per
// submap on sensornet/robot/submap), the locked sensors added to that graph and solved with
// it (JointGraph, joint_graph.hpp), and the robot's map rendered again from the optimised
// submap poses. The sensors, fixed and seen from submaps made far apart in time, hold the
// robot's map in place; their poses come out of the joint solve, not out of one registration
// against a map the robot's drift went into.
//
// No DDS. The driver feeds it what arrives and asks for a solve when the global map is due.

#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/fusion/joint_graph.hpp"
#include "sensornet/fusion/map_joiner.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/messages/robot_graph.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::fusion {

struct MapJoiningOptions {
  // Off: the global map is the robot's map joined with the sensors at their registrations,
  // as without a back end.
  bool enabled = false;
  // s between two solves (each matches every locked sensor against the submaps that saw
  // it: seconds on a building's worth); a new graph revision or a new lock is needed too.
  double min_period = 10.0;
  // Each scan goes into the two newest submaps (SubmapBackend): 0.5 counts it once when the
  // submaps are joined into the robot's map.
  double submap_weight = 0.5;
  JointGraphOptions graph;
  void validate() const;  // throws std::invalid_argument naming the field
};

// "<robot>/submap/<node>" -> node; nullopt for any other id.
std::optional<uint32_t> submap_node_of(const std::string& map_id, const std::string& robot_id);

struct JoinedMaps {
  uint64_t revision = 0;  // the graph's
  std::map<std::string, JointSensorResult> sensors;
  OccupancyGrid robot_map;  // the submaps at their optimised poses
  std::size_t sensor_edges = 0;
  std::size_t matches_tried = 0;  // sensor-submap pairs whose overlap asked for an ICP
  std::size_t submaps = 0;
  double seconds = 0.0;  // wall clock of the solve, reports only
};

class MapJoining {
 public:
  MapJoining(const MapJoiningOptions& options, std::string robot_id);

  // The newest graph is kept: a revision older than the one held is ignored, the same
  // revision with more submaps (robot_node sends one per finished submap) replaces it.
  // Throws std::invalid_argument (pose_graph::from_message) for a graph the optimiser
  // refuses or a submap node outside it; the one held stays.
  void on_graph(const RobotGraph& graph);
  // A finished submap; false when its id names no submap of this robot.
  bool on_submap(const OccupancyGrid& grid);

  // A graph is there and every finished submap it names has its grid.
  bool ready() const;
  // Finished submaps the graph names whose grids have not arrived (0 without a graph).
  std::size_t missing_submaps() const;
  // Whether solve() would give something new at `now`: ready, min_period since the last
  // solve, and a graph taken since or another set of locked sensors (ids, sorted) than the
  // last solve had.
  bool due(double now, const std::vector<std::string>& locked) const;
  // The joint solve of the latest graph with `sensors` (locked, each with its local map).
  // Throws std::invalid_argument when not ready() or for a submap grid JointGraph refuses;
  // a solve that threw is not due again until the graph or the locks change.
  JoinedMaps solve(double now, const std::vector<JointSensor>& sensors);
  // solve() on a thread of its own, for a live server whose loop must not stop for the
  // seconds the matches take: the graph, the submaps and the sensors' local maps are copied
  // (what arrives meanwhile goes into the next solve). False, and nothing started, while one
  // runs or when not ready(). Its result comes from poll().
  bool start(double now, const std::vector<JointSensor>& sensors);
  bool running() const { return task_.valid(); }
  // The started solve's result once it is done (with `wait`, blocks until it is); nullopt
  // while it runs or when none was started. Rethrows what the solve threw.
  std::optional<JoinedMaps> poll(bool wait = false);

  const MapJoiningOptions& options() const { return options_; }
  uint64_t revision() const { return graph_ ? graph_->revision : 0; }
  std::size_t submaps_held() const { return submaps_.size(); }
  std::size_t solves() const { return solves_; }
  std::size_t graphs() const { return graphs_; }  // taken

 private:
  MapJoiningOptions options_;
  std::string robot_id_;
  std::optional<RobotGraph> graph_;
  // What one solve works on, apart from what keeps arriving.
  struct Task {
    RobotGraph graph;
    pose_graph::PoseGraph pose_graph;
    std::vector<JointSubmap> submaps;
    std::vector<JointSensor> sensors;
    std::vector<OccupancyGrid> local_maps;  // owned copies, when run on the worker
  };
  Task task_of(double now, const std::vector<JointSensor>& sensors);  // the bookkeeping too
  JoinedMaps run(const Task& task);

  std::optional<pose_graph::PoseGraph> pose_graph_;                   // graph_, for the optimiser
  std::map<uint32_t, std::shared_ptr<const OccupancyGrid>> submaps_;  // by node
  JointGraph joint_;  // its submap cache: only one solve at a time touches it
  double last_solve_ = 0.0;
  std::size_t solved_graphs_ = 0;  // graphs_ at the last solve
  std::vector<std::string> solved_locked_;
  std::size_t solves_ = 0;  // that succeeded
  std::size_t tries_ = 0;
  std::size_t graphs_ = 0;
  // Last: destroyed first, so a solve still running is waited for before joint_ goes.
  std::future<JoinedMaps> task_;
};

}  // namespace sensornet::fusion

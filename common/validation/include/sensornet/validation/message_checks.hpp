#pragma once
// One check per message type, run at a node's boundary before the message reaches an
// algorithm: every field against the physical bounds (InputBounds). A message that fails is
// rejected whole, with a reason key (counted per reason in NodeStatus: rejected.<reason>)
// and a detail for people. The algorithms behind may then assume finite, consistent input.

#include <optional>
#include <string>

#include "sensornet/messages/messages.hpp"
#include "sensornet/validation/input_bounds.hpp"

namespace sensornet::validation {

struct Rejection {
  std::string reason;  // a stable key: "scan.ranges", "map.resolution", "odometry.step", ...
  std::string detail;  // what was wrong, with the values
};

// Maps (a sensor's local map, the robot's map): an id; resolution in bounds; a finite origin
// whose map lies within the world extent; width x height cells, data of that size, at most
// max_map_cells; cell values -1 (unknown) or 0..100.
std::optional<Rejection> check_map(const OccupancyGrid& map, const InputBounds& bounds);
// Scans: an id; 1..max_beams ranges; finite angles whose beams span at most a turn; timing
// finite, >= 0, the beams within max_scan_duration; range limits ordered; every range +-inf
// (no return, too close) or in [0, max_range] (NaN and negative are never readings);
// intensities absent or one per range.
std::optional<Rejection> check_scan(const LaserScan& scan, const InputBounds& bounds);
// Odometry: an id; a finite pose within the world extent; a finite twist. Whether the step
// from the last sample is possible is OdometryGate's.
std::optional<Rejection> check_odometry(const Odometry& odometry, const InputBounds& bounds);
// A sensor's pose estimate: an id; a finite pose within the world extent; scores in [0, 1].
std::optional<Rejection> check_estimate(const SensorPoseEstimate& estimate,
                                        const InputBounds& bounds);
// At a device's boundary (sensor_node): its NaN and negative readings become -inf (no
// reading: nothing is mapped along the beam), so that what goes on the wire passes
// check_scan(). Returns how many beams were marked.
std::size_t mark_invalid_beams(LaserScan& scan);
// Motion events: an id; finite points within the world extent, point_count matching.
std::optional<Rejection> check_motion(const MotionEvent& event, const InputBounds& bounds);
// A robot's pose graph: an id; at most max_graph_nodes nodes and 10 x as many edges; node
// poses finite within the world extent; every edge between two distinct nodes of the graph,
// its measurement finite, its information finite, symmetric (to rounding) with a
// non-negative diagonal, its loss a known kind (0..2) with a finite positive scale; every
// submap node a node of the graph, no more of them than nodes. Whether the information is
// positive definite is the pose graph's to judge (PoseGraph::add_edge).
std::optional<Rejection> check_graph(const RobotGraph& graph, const InputBounds& bounds);
// Node status: an id; a finite, non-negative uptime.
std::optional<Rejection> check_status(const NodeStatus& status);

}  // namespace sensornet::validation

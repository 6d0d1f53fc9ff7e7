#pragma once
// A fixture of the joint-graph tests: two submaps of the robot's on the Intel lab's path,
// a fixed sensor between them, and a robot graph whose chain drifted.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "intel_sensor_fixtures.hpp"
#include "sensornet/fusion/joint_graph.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/pose_graph/graph_message.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::fusion::testing_support {

using sensornet::fusion::testing::intel_world;
using sensornet::fusion::testing::kIntel;
using sensornet::fusion::testing::local_map;

inline double distance(const Pose2D& a, const Pose2D& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
inline double turn(const Pose2D& a, const Pose2D& b) {
  return std::abs(geometry::wrap_angle(a.theta - b.theta));
}

// Two "submaps" of the robot's, taken a metre apart on the Intel lab's path (grids in their
// own frames), and the robot's graph between them with a chain that drifted: B's pose is
// off by 0.15 m and 2 deg, and the chain claims only 0.1 m / 3 deg of precision (a long
// loop the robot did not close).
struct DriftedPair {
  Pose2D a, b;    // the submaps' true frames
  Pose2D sensor;  // a fixed sensor between them, true pose
  pose_graph::PoseGraph graph;
  pose_graph::NodeId node_a = 0, node_b = 0;
  std::vector<JointSubmap> submaps;
  OccupancyGrid sensor_map;
  static constexpr double kDriftX = 0.15, kDriftY = -0.05, kDriftTheta = 0.035;

  DriftedPair() {
    std::vector<Pose2D> path;
    logs::CarmenReader reader(kIntel);
    while (auto r = reader.next_scan()) path.push_back(r->pose);
    // Where the robot is in a room, not mid-corridor; any stretch of a metre does.
    const std::size_t k = path.size() / 3;
    std::size_t m = k;
    while (m + 1 < path.size() && distance(path[m], path[k]) < 1.0) ++m;
    a = path[k];
    b = path[m];
    const Pose2D mid = path[(k + m) / 2];
    sensor = {mid.x, mid.y, mid.theta + 1.2};
    // A submap: what the robot saw within 8 m of its frame, in that frame (the world's
    // cells there; the robot's lidar sees farther than the sensor's).
    auto grid_at = [](const Pose2D& p) {
      const OccupancyGrid& w = sensornet::fusion::testing::intel();
      const auto r = static_cast<long>(8.0 / w.resolution);
      const long cx = static_cast<long>((p.x - w.origin.x) / w.resolution);
      const long cy = static_cast<long>((p.y - w.origin.y) / w.resolution);
      auto g = std::make_shared<OccupancyGrid>();
      g->resolution = w.resolution;
      g->width = g->height = static_cast<uint32_t>(2 * r);
      g->data.assign(static_cast<std::size_t>(4 * r * r), OccupancyGrid::kUnknown);
      for (long y = 0; y < 2 * r; ++y) {
        for (long x = 0; x < 2 * r; ++x) {
          const long wx = cx - r + x, wy = cy - r + y;
          if (wx < 0 || wy < 0 || wx >= static_cast<long>(w.width) ||
              wy >= static_cast<long>(w.height))
            continue;
          g->data[static_cast<std::size_t>(y * 2 * r + x)] =
              w.data[static_cast<std::size_t>(wy) * w.width + static_cast<std::size_t>(wx)];
        }
      }
      const Pose2D corner{w.origin.x + static_cast<double>(cx - r) * w.resolution,
                          w.origin.y + static_cast<double>(cy - r) * w.resolution, 0.0};
      g->origin = geometry::between(p, corner);
      return g;
    };
    node_a = graph.add_node(a, 2, true);
    const Pose2D truth_ab = geometry::between(a, b);
    const Pose2D drifted = geometry::compose(truth_ab, Pose2D{kDriftX, kDriftY, kDriftTheta});
    node_b = graph.add_node(geometry::compose(a, drifted), 2);
    Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
    info(0, 0) = info(1, 1) = 1.0 / (0.1 * 0.1);
    info(2, 2) = 1.0 / (0.05 * 0.05);
    graph.add_edge(node_a, node_b, drifted, info);
    // Between the two passes, a submap far from the sensor (the robot elsewhere), which
    // gets no edge.
    const pose_graph::NodeId elsewhere =
        graph.add_node(geometry::compose(a, Pose2D{60.0, 0.0, 0.0}), 2);
    graph.add_edge(node_a, elsewhere, Pose2D{60.0, 0.0, 0.0}, info);
    submaps = {
        {node_a, grid_at(a)}, {elsewhere, grid_at(graph.pose(elsewhere))}, {node_b, grid_at(b)}};
    sensor_map = local_map(intel_world(), sensor, 13);
  }
};

// The graph as robot_node sends it (robot "robot", frame "map").
inline RobotGraph message_of(const pose_graph::PoseGraph& g, uint64_t revision,
                             const std::vector<uint32_t>& submaps) {
  RobotGraph m = pose_graph::to_message(g, submaps);
  m.robot_id = "robot";
  m.header.frame_id = "map";
  m.revision = revision;
  return m;
}

// A finished submap as robot_node sends it.
inline OccupancyGrid submap_message(const JointSubmap& s, const std::string& robot = "robot") {
  OccupancyGrid g = *s.grid;
  g.map_id = robot + "/submap/" + std::to_string(s.node);
  g.header.frame_id = g.map_id;
  return g;
}

}  // namespace sensornet::fusion::testing_support

// fusion::JointGraph: the robot's graph with the fixed sensors added, solved together.
#include "sensornet/fusion/joint_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "intel_sensor_fixtures.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/logs/carmen_reader.hpp"

namespace sensornet::fusion {
namespace {

using testing::intel_world;
using testing::kIntel;
using testing::local_map;

double distance(const Pose2D& a, const Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }
double turn(const Pose2D& a, const Pose2D& b) {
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
      const OccupancyGrid& w = testing::intel();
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

TEST(JointGraph, ASensorSeenFromTwoSubmapsPullsADriftedChainBackAndKeepsItsOwnPose) {
  DriftedPair p;
  JointGraph joint;
  // Fusion's estimate: against the robot's drifted map, a few centimetres off.
  const Pose2D estimate = geometry::compose(p.sensor, Pose2D{0.04, -0.03, 0.01});
  const JointResult r = joint.solve(p.graph, p.submaps, {{"s", estimate, &p.sensor_map}});
  ASSERT_EQ(r.sensor_edges, 2U);
  EXPECT_EQ(r.sensors.at("s").edges, 2U);
  EXPECT_EQ(r.sensors.at("s").outliers, 0U);
  ASSERT_EQ(r.node_poses.size(), 3U);
  // The fixed submap stays; the drifted one comes back from 0.16 m to within 2 cm.
  EXPECT_EQ(r.node_poses[p.node_a].x, p.a.x);
  EXPECT_GT(distance(p.graph.pose(p.node_b), p.b), 0.15);
  EXPECT_LT(distance(r.node_poses[p.node_b], p.b), 0.02);
  EXPECT_LT(turn(r.node_poses[p.node_b], p.b), 0.3 * M_PI / 180.0);
  const Pose2D s = r.sensors.at("s").pose;
  EXPECT_LT(distance(s, p.sensor), 0.02);
  EXPECT_LT(turn(s, p.sensor), 0.5 * M_PI / 180.0);
}

TEST(JointGraph, ASensorMatchedOnceIsALeafAndKeepsItsEstimate) {
  DriftedPair p;
  const Pose2D estimate = geometry::compose(p.sensor, Pose2D{0.04, -0.03, 0.01});
  const std::vector<JointSubmap> only_a = {p.submaps[0]};
  const JointResult r = JointGraph().solve(p.graph, only_a, {{"s", estimate, &p.sensor_map}});
  EXPECT_EQ(r.matches_tried, 1U);
  EXPECT_EQ(r.sensor_edges, 0U);
  EXPECT_EQ(r.sensors.at("s").pose.x, estimate.x);
  // Asked for one match, the same sensor gets its edge.
  JointGraphOptions o;
  o.min_edges = 1;
  EXPECT_EQ(JointGraph(o).solve(p.graph, only_a, {{"s", estimate, &p.sensor_map}}).sensor_edges,
            1U);
}

TEST(JointGraph, WithoutSensorsTheRobotGraphIsLeftAsItIs) {
  DriftedPair p;
  JointGraph joint;
  const JointResult r = joint.solve(p.graph, p.submaps, {});
  EXPECT_EQ(r.sensor_edges, 0U);
  ASSERT_EQ(r.node_poses.size(), 3U);
  EXPECT_EQ(r.node_poses[p.node_b].x, p.graph.pose(p.node_b).x);
  EXPECT_EQ(r.node_poses[p.node_b].theta, p.graph.pose(p.node_b).theta);
}

TEST(JointGraph, ASensorNoSubmapObservedGetsNoEdgeAndKeepsItsEstimate) {
  DriftedPair p;
  JointGraph joint;
  // Ten metres away, its walls in ground neither submap saw.
  const Pose2D far = geometry::compose(p.sensor, Pose2D{10.0, 0.0, 0.0});
  const OccupancyGrid map = local_map(intel_world(), p.sensor, 13);
  const JointResult r = joint.solve(p.graph, p.submaps, {{"far", far, &map}});
  EXPECT_EQ(r.matches_tried, 0U);
  EXPECT_EQ(r.sensors.at("far").edges, 0U);
  EXPECT_EQ(r.sensors.at("far").pose.x, far.x);
  EXPECT_EQ(r.node_poses[p.node_b].x, p.graph.pose(p.node_b).x);
}

TEST(JointGraph, BadInputsAndOptionsAreNamed) {
  DriftedPair p;
  JointGraph joint;
  std::vector<JointSubmap> unknown = {{7, p.submaps[0].grid}};
  EXPECT_THROW(joint.solve(p.graph, unknown, {}), std::invalid_argument);
  std::vector<JointSubmap> no_grid = {{p.node_a, nullptr}};
  EXPECT_THROW(joint.solve(p.graph, no_grid, {}), std::invalid_argument);
  EXPECT_THROW(joint.solve(p.graph, p.submaps, {{"s", p.sensor, nullptr}}), std::invalid_argument);
  auto message = [](JointGraphOptions o) {
    try {
      JointGraph{o};
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  JointGraphOptions o;
  o.min_known = 0.0;
  EXPECT_NE(message(o).find("min_known"), std::string::npos);
  o = {};
  o.gnc_scale_factors = {5.0, 20.0, 1.0};
  EXPECT_NE(message(o).find("gnc_scale_factors"), std::string::npos);
  o = {};
  o.loss_scale = std::nan("");
  EXPECT_NE(message(o).find("loss_scale"), std::string::npos);
}

}  // namespace
}  // namespace sensornet::fusion

// fusion::JointGraph: the robot's graph with the fixed sensors added, solved together.
#include "sensornet/fusion/joint_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "drifted_pair.hpp"
#include "intel_sensor_fixtures.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/logs/carmen_reader.hpp"

namespace sensornet::fusion {
namespace {

using namespace testing_support;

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

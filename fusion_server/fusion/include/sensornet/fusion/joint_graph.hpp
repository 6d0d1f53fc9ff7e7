#pragma once
// Map joining with uncertainty, as a pose graph: the robot's own graph (its scan and submap
// nodes, every edge it has, from robot_node's back end) with the fixed sensors added as
// nodes, each tied to the robot's finished submaps it is registered against, and the whole
// optimised together. The seed system joined local maps with their covariances (EKF map
// joining: stack the maps, impose the constraints from the matches, compound with the
// Jacobians of ⊕); here the constraint is a sensor's pose in a submap's frame from ICP, with
// the covariance of that match, and the joining is sparse pose adjustment (Konolige et al.,
// IROS 2010; Hess et al., ICRA 2016) under a robust loss (pose_graph::robust_solve).
//
// Why: a sensor registered against the robot's whole map inherits the map's errors where the
// robot drifted (walls doubled between passes, a wing bent), and says nothing back. Against
// each submap on its own, the sensor sees one pass at a time; a sensor seen from submaps made
// on passes far apart in time is a loop closure the robot may not have found, and every
// sensor holds the submaps around it in place. The sensors' poses then come out of the
// optimised graph, not out of one registration against a drifted picture.
//
// No DDS. The graph and the submaps' grids are the caller's (robot_node's back end in the
// scenario runner; fusion_server once robot_node publishes them).

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sensornet/fusion/field_refinement.hpp"
#include "sensornet/messages/common.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/pose_graph/optimize.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"
#include "sensornet/registration/icp.hpp"

namespace sensornet::fusion {

// Every length in metres, every angle in radians. validate() throws std::invalid_argument
// naming the first bad field.
struct JointGraphOptions {
  // A sensor is registered against a finished submap when at least this share of its walls,
  // at its current estimate, fall in cells the submap observed: the submap saw the sensor's
  // surroundings. Half: a submap is a few metres of the robot's path and sees a room from
  // one side.
  double min_known = 0.5;
  // The match is kept when ICP converged with at least this many of the sensor's walls on
  // submap walls (the registration gate's min_points: what a local map needs to say
  // anything; a submap sees a wall from one side only, so a share of the walls would ask
  // for what it cannot see), within max_rms, and ICP moved the sensor by no more than the
  // gate lets a refinement move (QualityThresholds::max_refinement_shift / _turn): the
  // sensor is locked, so its estimate is already that close. A match that is wrong
  // nonetheless disagrees with the others and the robust loss drops it.
  std::size_t min_inliers = 60;
  // A sensor goes into the graph only with at least this many matches. With one, it is a
  // leaf: it adds nothing to the robot's graph (no loop through it) and its pose would rest
  // on one match against a few metres of path instead of its registration against the
  // whole map (Freiburg 079: the one-match sensors came out 15-20 mm worse). So it keeps
  // its estimate.
  std::size_t min_edges = 2;
  double max_rms = 0.06;
  double max_shift = 0.25;
  double max_turn = 0.09;
  // The edge's covariance: the ICP's normal equations scaled to the point model of the
  // robot's own edges (registration/match_covariance.hpp; BackendOptions'
  // points_per_independent and floors), on the submap's grid: both maps put their walls on
  // cells of that size.
  double points_per_independent = 16.0;
  double min_translation_sigma = 0.005;
  double min_rotation_sigma = 0.002;
  // Cauchy scale (whitened sigmas) of a sensor edge, as of the robot's closures
  // (BackendOptions::closure_loss_scale): a sensor that moved, or a match that slid, is an
  // outlier thousands of sigmas off.
  double loss_scale = 5.0;
  // Graduated non-convexity of the Cauchy edges (BackendOptions::gnc_scale_factors).
  std::vector<double> gnc_scale_factors = {100.0, 20.0, 5.0, 1.0};
  int iterations = 100;
  // Rounds of "solve, deactivate the sensor edges it flags as outliers" (the robot's own
  // edges are left as its back end judged them).
  int outlier_rounds = 3;
  // ICP's pose refined on the submap walls' likelihood field, as fusion's registration does
  // (field_refinement.hpp: ICP against one submap's jagged 5 cm outline is pulled a few
  // centimetres by what the sensor and the submap show differently).
  bool refine_on_field = true;
  FieldRefinementOptions field;
  registration::IcpOptions icp = [] {
    registration::IcpOptions o;
    o.max_iterations = 100;
    o.translation_epsilon = 1e-4;
    o.rotation_epsilon = 1e-4;
    o.max_correspondence_distance = 0.3;
    return o;
  }();

  void validate() const;
};

// A finished robot submap: its node in the robot's graph and its grid in its own frame.
struct JointSubmap {
  pose_graph::NodeId node = 0;
  std::shared_ptr<const OccupancyGrid> grid;
};

// A locked sensor: its estimate in the robot's map frame and its local map (own frame).
struct JointSensor {
  std::string id;
  Pose2D estimate;
  const OccupancyGrid* local_map = nullptr;
};

struct JointSensorResult {
  Pose2D pose;               // optimised; the estimate given when it has no edge
  std::size_t edges = 0;     // submaps it was matched against (0 below min_edges)
  std::size_t outliers = 0;  // of those, deactivated as outliers
};

struct JointResult {
  std::map<std::string, JointSensorResult> sensors;
  // Every node of the robot's graph (by NodeId) after the joint solve; the robot's poses
  // unchanged when no sensor edge was added.
  std::vector<Pose2D> node_poses;
  std::size_t sensor_edges = 0;
  std::size_t matches_tried = 0;
  pose_graph::OptimizeSummary summary;
  double match_seconds = 0.0;  // wall clock, reports only
};

class JointGraph {
 public:
  // Throws std::invalid_argument if options.validate() does.
  explicit JointGraph(const JointGraphOptions& options = {});
  ~JointGraph();
  JointGraph(const JointGraph&) = delete;
  JointGraph& operator=(const JointGraph&) = delete;

  // Throws std::invalid_argument for a submap whose node is not in `robot` or has no grid,
  // or a sensor without a local map. A submap's walls and ICP target are prepared once per
  // node and kept: a finished submap never changes in its frame.
  JointResult solve(const pose_graph::PoseGraph& robot, const std::vector<JointSubmap>& submaps,
                    const std::vector<JointSensor>& sensors);

  const JointGraphOptions& options() const { return options_; }

 private:
  struct Prepared;
  const Prepared& prepared(const JointSubmap& submap);

  JointGraphOptions options_;
  std::map<pose_graph::NodeId, std::unique_ptr<Prepared>> prepared_;
};

}  // namespace sensornet::fusion

#include "sensornet/fusion/joint_graph.hpp"

#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "sensornet/fusion/registration_pipeline.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/pose_graph/robust_solve.hpp"
#include "sensornet/registration/match_covariance.hpp"

namespace sensornet::fusion {
namespace {

// Kind of the sensor nodes added to the robot's graph (the robot's back end uses 1 and 2).
constexpr pose_graph::NodeKind kSensorNode = 3;

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("JointGraphOptions.") + field + ": " + what);
}

// Whether `p` (grid's parent frame) falls in or beside a cell the grid observed. A wall point
// lies on the edge between the wall's observed face and the unobserved cells behind it, so
// a shift of a fraction of a cell (the estimate's error, the drift of the submap's node)
// would put half of a sensor's walls behind their walls: the cell's neighbours count too.
bool known(const OccupancyGrid& g, const Pose2D& grid_T_frame, const Point2D& p) {
  const Point2D q = geometry::transform(grid_T_frame, p);
  const double inv = 1.0 / g.resolution;
  const long x = static_cast<long>(std::floor(q.x * inv));
  const long y = static_cast<long>(std::floor(q.y * inv));
  for (long cy = y - 1; cy <= y + 1; ++cy) {
    for (long cx = x - 1; cx <= x + 1; ++cx) {
      if (cx < 0 || cy < 0 || cx >= static_cast<long>(g.width) || cy >= static_cast<long>(g.height))
        continue;
      if (g.data[static_cast<std::size_t>(cy) * g.width + static_cast<std::size_t>(cx)] >= 0)
        return true;
    }
  }
  return false;
}

}  // namespace

void JointGraphOptions::validate() const {
  require(min_known > 0.0 && min_known <= 1.0, "min_known", "must be in (0, 1]");
  require(min_inliers >= 3, "min_inliers", "must be >= 3");
  require(min_edges >= 1, "min_edges", "must be >= 1");
  require(max_rms > 0.0, "max_rms", "must be > 0");
  require(max_shift > 0.0, "max_shift", "must be > 0");
  require(max_turn > 0.0, "max_turn", "must be > 0");
  require(points_per_independent >= 1.0, "points_per_independent", "must be >= 1");
  require(min_translation_sigma > 0.0, "min_translation_sigma", "must be > 0");
  require(min_rotation_sigma > 0.0, "min_rotation_sigma", "must be > 0");
  require(std::isfinite(loss_scale) && loss_scale > 0.0, "loss_scale", "must be finite and > 0");
  require(!gnc_scale_factors.empty() && gnc_scale_factors.back() == 1.0, "gnc_scale_factors",
          "must end with 1");
  for (std::size_t i = 1; i < gnc_scale_factors.size(); ++i) {
    require(gnc_scale_factors[i] < gnc_scale_factors[i - 1], "gnc_scale_factors",
            "must be decreasing");
  }
  require(iterations >= 1, "iterations", "must be >= 1");
  require(outlier_rounds >= 0, "outlier_rounds", "must be >= 0");
  icp.validate();
  field.validate();
}

struct JointGraph::Prepared {
  std::shared_ptr<const OccupancyGrid> grid;
  Pose2D grid_T_submap;  // the grid's cells from the submap frame (its origin's inverse)
  std::unique_ptr<registration::IcpTarget> target;
  std::unique_ptr<LikelihoodField> field;
};

JointGraph::JointGraph(const JointGraphOptions& options) : options_(options) {
  options_.validate();
}

JointGraph::~JointGraph() = default;

const JointGraph::Prepared& JointGraph::prepared(const JointSubmap& submap) {
  auto& slot = prepared_[submap.node];
  if (!slot || slot->grid != submap.grid) {
    auto p = std::make_unique<Prepared>();
    p->grid = submap.grid;
    p->grid_T_submap = geometry::inverse(submap.grid->origin);
    const std::vector<Point2D> walls = surface_points(*submap.grid);
    p->target = std::make_unique<registration::IcpTarget>(walls, options_.icp);
    if (options_.refine_on_field)
      p->field = std::make_unique<LikelihoodField>(walls, options_.field);
    slot = std::move(p);
  }
  return *slot;
}

JointResult JointGraph::solve(const pose_graph::PoseGraph& robot,
                              const std::vector<JointSubmap>& submaps,
                              const std::vector<JointSensor>& sensors) {
  for (const JointSubmap& s : submaps) {
    if (s.node >= robot.nodes())
      throw std::invalid_argument("JointGraph: submap node not in graph");
    if (!s.grid || !(s.grid->resolution > 0.0) ||
        s.grid->data.size() != static_cast<std::size_t>(s.grid->width) * s.grid->height) {
      throw std::invalid_argument("JointGraph: submap without a valid grid");
    }
  }
  JointResult result;
  pose_graph::PoseGraph graph = robot;
  const auto first_sensor_edge = static_cast<pose_graph::EdgeId>(graph.edges());
  std::vector<std::pair<std::string, pose_graph::EdgeId>> edge_sensor;
  std::map<std::string, pose_graph::NodeId> node_of;

  const auto t0 = std::chrono::steady_clock::now();
  for (const JointSensor& sensor : sensors) {
    if (sensor.local_map == nullptr) {
      throw std::invalid_argument("JointGraph: sensor '" + sensor.id + "' without a local map");
    }
    JointSensorResult& out = result.sensors[sensor.id];
    out.pose = sensor.estimate;
    const std::vector<Point2D> walls = surface_points(*sensor.local_map);
    if (walls.empty()) continue;
    struct Match {
      pose_graph::NodeId submap;
      Pose2D measured;
      Eigen::Matrix3d information;
    };
    std::vector<Match> matches;
    for (const JointSubmap& submap : submaps) {
      const Pose2D& submap_pose = robot.pose(submap.node);
      const Pose2D initial = geometry::between(submap_pose, sensor.estimate);
      const Prepared& p = prepared(submap);
      const Pose2D grid_T_sensor = geometry::compose(p.grid_T_submap, initial);
      std::size_t in_known = 0;
      for (const Point2D& w : walls) in_known += known(*p.grid, grid_T_sensor, w) ? 1U : 0U;
      const double n = static_cast<double>(walls.size());
      if (static_cast<double>(in_known) < options_.min_known * n) continue;
      ++result.matches_tried;
      const registration::IcpResult icp =
          registration::icp_point_to_line(walls, *p.target, initial, options_.icp);
      if (!icp.converged || icp.rms_error > options_.max_rms ||
          icp.inliers < options_.min_inliers ||
          std::hypot(icp.pose.x - initial.x, icp.pose.y - initial.y) > options_.max_shift ||
          std::abs(geometry::wrap_angle(icp.pose.theta - initial.theta)) > options_.max_turn) {
        continue;
      }
      Pose2D measured = icp.pose;
      if (p.field) measured = refine_on_field(*p.field, walls, icp.pose, options_.field).pose;
      const double r = p.grid->resolution;
      registration::MatchCovarianceModel model;
      model.point_variance = r * r / 12.0 * options_.points_per_independent;
      model.floor_translation_variance =
          options_.min_translation_sigma * options_.min_translation_sigma;
      model.floor_rotation_variance = options_.min_rotation_sigma * options_.min_rotation_sigma;
      const auto cov = registration::shaped_covariance(icp.normal_matrix, model);
      if (!cov) continue;
      const Eigen::Matrix3d c =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(cov->data());
      Eigen::Matrix3d info = c.inverse();
      matches.push_back({submap.node, measured, 0.5 * (info + info.transpose())});
    }
    if (matches.size() < options_.min_edges) continue;
    const pose_graph::NodeId node = graph.add_node(sensor.estimate, kSensorNode);
    node_of[sensor.id] = node;
    for (const Match& m : matches) {
      edge_sensor.emplace_back(sensor.id,
                               graph.add_edge(m.submap, node, m.measured, m.information,
                                              pose_graph::Loss::cauchy(options_.loss_scale)));
    }
    out.edges = matches.size();
  }
  result.match_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.sensor_edges = edge_sensor.size();

  if (!edge_sensor.empty()) {
    for (int round = 0;; ++round) {
      const pose_graph::OptimizeResult solved = pose_graph::robust_solve(
          graph, options_.gnc_scale_factors, options_.iterations, first_sensor_edge);
      result.summary = solved.summary;
      graph.apply(solved);
      if (round >= options_.outlier_rounds) break;
      std::size_t dropped = 0;
      for (const auto& [id, e] : edge_sensor) {
        if (graph.edge(e).active && solved.edges[e].outlier) {
          graph.set_edge_active(e, false);
          ++result.sensors[id].outliers;
          ++dropped;
        }
      }
      if (dropped == 0) break;
    }
  }
  result.node_poses = graph.poses();
  result.node_poses.resize(robot.nodes());  // the robot's nodes; the sensors' come after
  for (const auto& [id, node] : node_of) result.sensors[id].pose = graph.pose(node);
  return result;
}

}  // namespace sensornet::fusion

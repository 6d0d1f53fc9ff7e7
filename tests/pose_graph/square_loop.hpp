#pragma once
// The synthetic loop the pose graph tests share: 100 poses round a 10 m square, 0.4 m apart,
// whose odometry edges all carry the same heading bias, so that dead reckoning ends metres
// from the start. Everything is exact arithmetic on known poses: no random noise.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"

namespace sensornet::pose_graph::testing {

inline constexpr std::size_t kSide = 25;       // poses per side
inline constexpr double kStep = 0.4;           // m
inline constexpr double kHeadingBias = 0.005;  // rad per step: half the odometry's sigma

inline Eigen::Matrix3d information(double sigma_xy, double sigma_theta) {
  return Eigen::Vector3d(1.0 / (sigma_xy * sigma_xy), 1.0 / (sigma_xy * sigma_xy),
                         1.0 / (sigma_theta * sigma_theta))
      .asDiagonal();
}
// Wheel odometry per step; a scan-matched loop closure, sharper in heading.
inline Eigen::Matrix3d odometry_information() { return information(0.01, 0.01); }
inline Eigen::Matrix3d closure_information() { return information(0.01, 0.002); }

// Counter-clockwise from the origin, heading along each side.
inline std::vector<Pose2D> square_truth() {
  std::vector<Pose2D> truth;
  const double side = kStep * static_cast<double>(kSide);
  const Pose2D corners[4] = {{0, 0, 0}, {side, 0, 0}, {side, side, 0}, {0, side, 0}};
  for (int k = 0; k < 4; ++k) {
    const double heading = geometry::wrap_angle(k * M_PI / 2.0);
    for (std::size_t j = 0; j < kSide; ++j) {
      const double d = kStep * static_cast<double>(j);
      truth.push_back(
          {corners[k].x + d * std::cos(heading), corners[k].y + d * std::sin(heading), heading});
    }
  }
  return truth;
}

struct SquareLoop {
  std::vector<Pose2D> truth;
  PoseGraph graph;  // dead-reckoned nodes, odometry edges, the true closure; node 0 fixed
  EdgeId closure = 0;
};

// Odometry edge i -> i+1 measures the true step with its heading off by kHeadingBias. The loop
// closure (last node -> node 0) is exact. Nodes start where the odometry puts them.
inline SquareLoop drifting_square(Loss closure_loss = Loss::none()) {
  SquareLoop loop;
  loop.truth = square_truth();
  const auto& truth = loop.truth;
  Pose2D dead_reckoning = truth[0];
  loop.graph.add_node(dead_reckoning, 0, true);
  for (std::size_t i = 0; i + 1 < truth.size(); ++i) {
    Pose2D z = geometry::between(truth[i], truth[i + 1]);
    z.theta += kHeadingBias;
    dead_reckoning = geometry::compose(dead_reckoning, z);
    loop.graph.add_node(dead_reckoning);
    loop.graph.add_edge(static_cast<NodeId>(i), static_cast<NodeId>(i + 1), z,
                        odometry_information());
  }
  const auto last = static_cast<NodeId>(truth.size() - 1);
  loop.closure = loop.graph.add_edge(last, 0, geometry::between(truth[last], truth[0]),
                                     closure_information(), closure_loss);
  return loop;
}

inline double position_gap(const Pose2D& a, const Pose2D& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

// The largest distance between corresponding poses.
inline double max_position_gap(const std::vector<Pose2D>& a, const std::vector<Pose2D>& b) {
  double gap = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    gap = std::max(gap, position_gap(a[i], b[i]));
  }
  return gap;
}

inline double max_heading_gap(const std::vector<Pose2D>& a, const std::vector<Pose2D>& b) {
  double gap = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    gap = std::max(gap, std::abs(geometry::wrap_angle(a[i].theta - b[i].theta)));
  }
  return gap;
}

inline std::vector<Pose2D> poses_of(const PoseGraph& graph) { return graph.poses(); }

}  // namespace sensornet::pose_graph::testing

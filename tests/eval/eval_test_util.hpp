#pragma once
// Helpers for the eval tests: building trajectories by hand, temporary files.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensornet/eval/relations.hpp"
#include "sensornet/eval/trajectory.hpp"
#include "sensornet/testing/temp_dir.hpp"

namespace sensornet::eval::testing {

constexpr double kPi = std::numbers::pi;
inline double deg(double d) { return d * kPi / 180.0; }

inline Trajectory make_trajectory(std::string name, std::vector<StampedPose> poses) {
  Trajectory t;
  t.name = std::move(name);
  t.poses = std::move(poses);
  for (std::size_t i = 0; i < t.poses.size(); ++i) t.lines.push_back(i + 1);
  return t;
}

// Poses obtained by composing relative motions (dx, dy, dtheta in the moving frame).
struct Step {
  double dx, dy, dtheta;
};
inline std::vector<StampedPose> integrate(const std::vector<Step>& steps, double dt = 0.1) {
  std::vector<StampedPose> poses{{0.0, 0.0, 0.0, 0.0}};
  for (const Step& s : steps) {
    const StampedPose& p = poses.back();
    const double c = std::cos(p.theta);
    const double sn = std::sin(p.theta);
    poses.push_back(
        {p.t + dt, p.x + c * s.dx - sn * s.dy, p.y + sn * s.dx + c * s.dy, p.theta + s.dtheta});
  }
  return poses;
}

// a ⊕ (dx, dy, dtheta): a motion given in a's frame, written out here rather than taken from
// the library's geometry so the tests check it against an independent composition.
inline StampedPose compose(const StampedPose& a, double dx, double dy, double dtheta, double t) {
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  return {t, a.x + c * dx - s * dy, a.y + s * dx + c * dy, a.theta + dtheta};
}

// A trajectory that is exact for a spanning tree of the relations' graph (nodes: the
// relations' timestamps): a breadth-first search from the first relation's t1 places each
// timestamp the first time a relation reaches it, forwards (P2 = P1 ⊕ r) or backwards
// (P1 = P2 ⊕ inv(r)); a timestamp in a part not reached starts its own part at the origin.
// The relations of the tree then score 0, the others their own inconsistency around loops.
// Poses sorted by time; `tree` (if given) gets the indices of the tree's relations.
inline Trajectory spanning_tree_trajectory(const Relations& relations,
                                           std::vector<std::size_t>* tree = nullptr) {
  std::map<double, std::size_t> node_of;
  std::vector<double> stamp;
  const auto node = [&](double t) {
    const auto [it, added] = node_of.emplace(t, stamp.size());
    if (added) stamp.push_back(t);
    return it->second;
  };
  struct Edge {
    std::size_t relation, other;
    bool forward;  // from t1 to t2
  };
  std::vector<std::vector<Edge>> edges;
  for (std::size_t r = 0; r < relations.relations.size(); ++r) {
    const std::size_t a = node(relations.relations[r].t1);
    const std::size_t b = node(relations.relations[r].t2);
    edges.resize(stamp.size());
    edges[a].push_back({r, b, true});
    edges[b].push_back({r, a, false});
  }
  std::vector<StampedPose> pose(stamp.size());
  std::vector<bool> placed(stamp.size(), false);
  for (std::size_t root = 0; root < stamp.size(); ++root) {
    if (placed[root]) continue;
    pose[root] = {stamp[root], 0.0, 0.0, 0.0};
    placed[root] = true;
    std::queue<std::size_t> todo;
    todo.push(root);
    while (!todo.empty()) {
      const std::size_t n = todo.front();
      todo.pop();
      for (const Edge& e : edges[n]) {
        if (placed[e.other]) continue;
        const Relation& r = relations.relations[e.relation];
        if (e.forward) {
          pose[e.other] = compose(pose[n], r.x, r.y, r.yaw, stamp[e.other]);
        } else {  // inv(r) = (-R^T t, -yaw)
          const double c = std::cos(r.yaw);
          const double s = std::sin(r.yaw);
          pose[e.other] =
              compose(pose[n], -c * r.x - s * r.y, s * r.x - c * r.y, -r.yaw, stamp[e.other]);
        }
        placed[e.other] = true;
        if (tree != nullptr) tree->push_back(e.relation);
        todo.push(e.other);
      }
    }
  }
  std::vector<StampedPose> sorted;
  for (const auto& [t, n] : node_of) sorted.push_back(pose[n]);
  return make_trajectory("tree.txt", std::move(sorted));
}

// A trajectory as a file's text: the timestamp with `time_decimals` decimals, or with 6
// significant digits (%g, what an ostream writes by default) when it is negative; the pose
// exactly (%.17g).
inline std::string trajectory_text(const Trajectory& trajectory, int time_decimals) {
  std::string text = "# timestamp x y theta\n";
  char buffer[128];
  for (const StampedPose& p : trajectory.poses) {
    if (time_decimals < 0) {
      std::snprintf(buffer, sizeof buffer, "%g", p.t);
    } else {
      std::snprintf(buffer, sizeof buffer, "%.*f", time_decimals, p.t);
    }
    text += buffer;
    std::snprintf(buffer, sizeof buffer, " %.17g %.17g %.17g\n", p.x, p.y, p.theta);
    text += buffer;
  }
  return text;
}

// A temporary directory, removed with everything in it, that writes text files.
class TempDir : public sensornet::testing::TempDir {
 public:
  TempDir() : sensornet::testing::TempDir("sensornet-eval") {}
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = path() / name;
    std::ofstream(file) << text;
    return file;
  }
};

}  // namespace sensornet::eval::testing

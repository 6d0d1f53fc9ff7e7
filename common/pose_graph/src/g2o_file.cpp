#include "sensornet/pose_graph/g2o_file.hpp"

#include <fmt/format.h>

#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace sensornet::pose_graph {
namespace {

const char* loss_name(LossKind k) {
  switch (k) {
    case LossKind::kNone: return "none";
    case LossKind::kHuber: return "huber";
    case LossKind::kCauchy: return "cauchy";
  }
  return "none";
}

}  // namespace

void write_g2o(const PoseGraph& graph, std::ostream& out) {
  out << "# sensornet pose graph: " << graph.nodes() << " nodes, " << graph.edges() << " edges\n";
  for (std::size_t i = 0; i < graph.nodes(); ++i) {
    const Node& n = graph.node_list()[i];
    out << fmt::format("VERTEX_SE2 {} {:.17g} {:.17g} {:.17g}\n", i, n.pose.x, n.pose.y,
                       n.pose.theta);
    if (n.kind != 0) out << fmt::format("# sensornet node_kind {} {}\n", i, n.kind);
  }
  for (std::size_t i = 0; i < graph.nodes(); ++i) {
    if (graph.node_list()[i].fixed) out << "FIX " << i << '\n';
  }
  for (std::size_t i = 0; i < graph.edges(); ++i) {
    const Edge& e = graph.edge_list()[i];
    const Eigen::Matrix3d& w = e.information;
    out << fmt::format(
        "EDGE_SE2 {} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n",
        e.from, e.to, e.measured.x, e.measured.y, e.measured.theta, w(0, 0), w(0, 1), w(0, 2),
        w(1, 1), w(1, 2), w(2, 2));
    if (e.loss.robust() || !e.active) {
      out << fmt::format("# sensornet edge_loss {} {} {:.17g} {}\n", i, loss_name(e.loss.kind),
                         e.loss.scale, e.active ? "active" : "inactive");
    }
  }
}

PoseGraph read_g2o(std::istream& in, const std::string& source) {
  PoseGraph graph;
  std::string line;
  std::size_t number = 0;
  auto fail = [&](const std::string& what) {
    return std::runtime_error(source + ":" + std::to_string(number) + ": " + what);
  };
  std::vector<std::size_t> fixed;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag)) continue;
    try {
      if (tag == "VERTEX_SE2") {
        std::size_t id = 0;
        Pose2D p;
        if (!(s >> id >> p.x >> p.y >> p.theta)) throw fail("VERTEX_SE2: expected id x y theta");
        if (id != graph.nodes()) {
          throw fail("VERTEX_SE2 " + std::to_string(id) + ": ids must be 0, 1, 2, ... in order");
        }
        graph.add_node(p);
      } else if (tag == "FIX") {
        std::size_t id = 0;
        if (!(s >> id)) throw fail("FIX: expected a vertex id");
        fixed.push_back(id);
      } else if (tag == "EDGE_SE2") {
        NodeId from = 0, to = 0;
        Pose2D m;
        double xx, xy, xt, yy, yt, tt;
        if (!(s >> from >> to >> m.x >> m.y >> m.theta >> xx >> xy >> xt >> yy >> yt >> tt)) {
          throw fail("EDGE_SE2: expected from to dx dy dtheta and 6 information values");
        }
        Eigen::Matrix3d w;
        w << xx, xy, xt, xy, yy, yt, xt, yt, tt;
        graph.add_edge(from, to, m, w);
      } else if (tag == "#") {
        std::string what;
        if (!(s >> what) || what != "sensornet") continue;
        std::string record;
        s >> record;
        if (record == "node_kind") {
          std::size_t id = 0;
          unsigned kind = 0;
          if (!(s >> id >> kind) || id >= graph.nodes() || kind > 0xffff) {
            throw fail("node_kind: expected a known vertex id and a kind");
          }
          graph.set_kind(static_cast<NodeId>(id), static_cast<NodeKind>(kind));
        } else if (record == "edge_loss") {
          std::size_t index = 0;
          std::string kind, state;
          double scale = 0.0;
          if (!(s >> index >> kind >> scale >> state) || index >= graph.edges()) {
            throw fail("edge_loss: expected a known edge index, a loss, its scale and a state");
          }
          Loss loss;
          if (kind == "none") {
            loss = Loss::none();
          } else if (kind == "huber") {
            loss = Loss::huber(scale);
          } else if (kind == "cauchy") {
            loss = Loss::cauchy(scale);
          } else {
            throw fail("edge_loss: unknown loss '" + kind + "'");
          }
          if (state != "active" && state != "inactive") {
            throw fail("edge_loss: state must be active or inactive");
          }
          graph.set_edge_loss(static_cast<EdgeId>(index), loss);
          graph.set_edge_active(static_cast<EdgeId>(index), state == "active");
        }
      } else {
        throw fail("unknown record '" + tag + "' (this reader knows VERTEX_SE2, EDGE_SE2, FIX)");
      }
    } catch (const std::invalid_argument& e) {
      throw fail(e.what());
    }
  }
  for (std::size_t id : fixed) {
    if (id >= graph.nodes()) {
      throw std::runtime_error(source + ": FIX " + std::to_string(id) + ": no such vertex");
    }
    graph.set_fixed(static_cast<NodeId>(id), true);
  }
  return graph;
}

}  // namespace sensornet::pose_graph

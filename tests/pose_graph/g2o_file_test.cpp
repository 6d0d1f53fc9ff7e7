// pose_graph g2o files: the drifting square with a robust closure, an inactive edge, a fixed
// node and node kinds reads back as the same graph, bit for bit; bad lines are named.

#include "sensornet/pose_graph/g2o_file.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "square_loop.hpp"

namespace sensornet::pose_graph {
namespace {

std::string message_of(const std::string& text) {
  std::istringstream in(text);
  try {
    read_g2o(in, "g.g2o");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PoseGraphG2o, AGraphReadsBackBitForBit) {
  auto loop = testing::drifting_square(Loss::cauchy(5.0));
  loop.graph.set_kind(3, 2);
  const EdgeId huber = loop.graph.add_edge(10, 60, Pose2D{0.1, -0.2, 0.3},
                                           testing::closure_information(), Loss::huber(2.0));
  loop.graph.set_edge_active(huber, false);
  loop.graph.optimize(OptimizerOptions{});  // poses that are not round numbers
  std::stringstream file;
  write_g2o(loop.graph, file);
  const PoseGraph back = read_g2o(file, "square.g2o");
  ASSERT_EQ(back.nodes(), loop.graph.nodes());
  ASSERT_EQ(back.edges(), loop.graph.edges());
  for (std::size_t i = 0; i < back.nodes(); ++i) {
    const Node& a = loop.graph.node_list()[i];
    const Node& b = back.node_list()[i];
    EXPECT_EQ(a.pose, b.pose) << i;
    EXPECT_EQ(a.kind, b.kind) << i;
    EXPECT_EQ(a.fixed, b.fixed) << i;
  }
  for (std::size_t i = 0; i < back.edges(); ++i) {
    const Edge& a = loop.graph.edge_list()[i];
    const Edge& b = back.edge_list()[i];
    EXPECT_EQ(a.from, b.from);
    EXPECT_EQ(a.to, b.to);
    EXPECT_EQ(a.measured, b.measured) << i;
    EXPECT_EQ(a.information, b.information) << i;
    EXPECT_EQ(a.loss.kind, b.loss.kind) << i;
    EXPECT_EQ(a.loss.scale, b.loss.scale) << i;
    EXPECT_EQ(a.active, b.active) << i;
  }
  // Optimising the copy gives the original's answer.
  PoseGraph copy = back;
  EXPECT_EQ(optimize(copy, OptimizerOptions{}).poses,
            optimize(loop.graph, OptimizerOptions{}).poses);
}

TEST(PoseGraphG2o, BadLinesAreNamed) {
  const std::string v = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n";
  EXPECT_NE(message_of("VERTEX_SE2 1 0 0 0\n").find("g.g2o:1: VERTEX_SE2 1: ids must be"),
            std::string::npos);
  EXPECT_NE(message_of(v + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0\n").find("g.g2o:3: EDGE_SE2: expected"),
            std::string::npos);
  EXPECT_NE(message_of(v + "EDGE_SE2 0 7 1 0 0 1 0 0 1 0 1\n").find("g.g2o:3:"), std::string::npos);
  // An information matrix that is not positive definite.
  EXPECT_NE(message_of(v + "EDGE_SE2 0 1 1 0 0 -1 0 0 1 0 1\n").find("g.g2o:3:"),
            std::string::npos);
  EXPECT_NE(message_of(v + "VERTEX_XYZ 2 0 0 0\n").find("unknown record 'VERTEX_XYZ'"),
            std::string::npos);
  EXPECT_NE(message_of(v + "FIX 9\n").find("FIX 9: no such vertex"), std::string::npos);
  EXPECT_NE(
      message_of(v + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n# sensornet edge_loss 0 tukey 1 active\n")
          .find("unknown loss 'tukey'"),
      std::string::npos);
  EXPECT_EQ(message_of(v + "# any other comment\n"), "(no error)");
}

}  // namespace
}  // namespace sensornet::pose_graph

// The fusion likelihood field (LikelihoodField) and the refinement on it: field values
// against the Gaussian of the distance to the nearest wall point, and refine_on_field
// recovering a known offset of a scan of a hand-made room.

#include "sensornet/fusion/field_refinement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace sensornet::fusion {
namespace {

double gauss(double d, double sigma) { return std::exp(-d * d / (2.0 * sigma * sigma)); }

// A fine lattice (2 mm nodes against sigma 40 mm) makes the bilinear interpolation's error
// at most h^2 / 8 * (|f_xx| + |f_yy|) <= 2 * 4e-6 / 8 / 0.0016 = 6.3e-4 anywhere (kTol adds
// float rounding), so the field can be compared with the Gaussian at arbitrary points,
// whatever the lattice's placement.
constexpr double kTol = 7e-4;
FieldRefinementOptions fine() {
  FieldRefinementOptions o;
  o.node_spacing = 0.002;
  o.sigma = 0.04;
  return o;
}

TEST(LikelihoodField, IsTheGaussianOfTheDistanceToTheNearestWallPoint) {
  const std::vector<Point2D> walls = {{0.0, 0.0}, {0.2, 0.05}};
  const LikelihoodField field(walls, fine());
  ASSERT_FALSE(field.empty());
  for (double x = -0.1; x <= 0.3; x += 0.0137) {
    for (double y = -0.1; y <= 0.15; y += 0.0113) {
      double d = 1e9;
      for (const Point2D& w : walls) d = std::min(d, std::hypot(x - w.x, y - w.y));
      // Within reach (3 sigma along each axis around the wall point, less one node for
      // the interpolation): the Gaussian. The reach is a square: beyond 3 sigma some
      // nodes (towards its corners) still carry the Gaussian, the others 0; beyond the
      // corners (3 sigma * sqrt 2) nothing does.
      if (d <= 0.12 - 0.003) {
        EXPECT_NEAR(field.at(x, y), gauss(d, 0.04), kTol) << x << ", " << y << " d " << d;
      } else if (d >= 0.12 * std::sqrt(2.0) + 0.003) {
        EXPECT_EQ(field.at(x, y), 0.0) << x << ", " << y << " d " << d;
      } else {
        EXPECT_GE(field.at(x, y), 0.0);
        EXPECT_LE(field.at(x, y), gauss(d - 0.003, 0.04) + kTol) << x << ", " << y;
      }
    }
  }
  // Hand-picked: on a wall point 1; one sigma off 0.6065; two sigma 0.1353.
  EXPECT_NEAR(field.at(0.0, 0.0), 1.0, kTol);
  EXPECT_NEAR(field.at(0.04, 0.0), 0.60653, kTol);
  EXPECT_NEAR(field.at(0.2, 0.05 - 0.08), 0.13534, kTol);
  // Far away and outside the lattice: 0.
  EXPECT_EQ(field.at(5.0, 5.0), 0.0);
  EXPECT_EQ(field.at(-5.0, 0.0), 0.0);
}

TEST(LikelihoodField, DefaultLatticeIsExactAtItsNodesAndBilinearBetween) {
  // Default 25 mm nodes: the value at any point lies between the Gaussian's values at the
  // nearest and farthest corner of the cell of nodes around it.
  const std::vector<Point2D> walls = {{1.0, 2.0}};
  const LikelihoodField field(walls);
  for (double d = 0.0; d <= 0.1; d += 0.005) {
    const double v = field.at(1.0 + d, 2.0);
    const double diag = 0.025 * std::sqrt(2.0);
    EXPECT_LE(v, gauss(std::max(0.0, d - diag), 0.04) + 1e-6) << d;
    EXPECT_GE(v, gauss(d + diag, 0.04) - 1e-6) << d;
  }
}

TEST(LikelihoodField, ScoreIsTheMeanFieldValueAtTheTransformedPoints) {
  const std::vector<Point2D> walls = {{0.0, 0.0}, {1.0, 0.0}};
  const LikelihoodField field(walls, fine());
  // Pose (0.5, 0, 90 deg): sensor point (0, 0.5) -> world (0, 0), (0, -0.46) -> (0.96, 0).
  const Pose2D pose{0.5, 0.0, M_PI / 2};
  const std::vector<Point2D> pts = {{0.0, 0.5}, {0.0, -0.46}, {3.0, 3.0}};
  const double expected = (1.0 + gauss(0.04, 0.04) + 0.0) / 3.0;
  EXPECT_NEAR(field.score(pts, pose), expected, kTol);
  EXPECT_EQ(field.score({}, pose), 0.0);
  EXPECT_EQ(LikelihoodField({}, fine()).score(pts, pose), 0.0);
  EXPECT_TRUE(LikelihoodField({}, fine()).empty());
}

// The outline of a 4 m x 3 m room with a pillar, one point per cm along each wall in turn,
// placed in the world at `place`.
std::vector<Point2D> room_outline(double offset, const Pose2D& place) {
  std::vector<Point2D> local;
  for (double s = offset; s < 4.0; s += 0.01) local.push_back({s, 0.0});
  for (double s = offset; s < 3.0; s += 0.01) local.push_back({4.0, s});
  for (double s = offset; s < 4.0; s += 0.01) local.push_back({s, 3.0});
  for (double s = offset; s < 3.0; s += 0.01) local.push_back({0.0, s});
  for (double s = offset; s < 1.0; s += 0.01) local.push_back({2.0 + s, 1.5});
  for (double s = offset; s < 1.0; s += 0.01) local.push_back({2.0, 1.5 + s});
  std::vector<Point2D> out;
  const double c = std::cos(place.theta), sn = std::sin(place.theta);
  for (const Point2D& p : local)
    out.push_back({place.x + c * p.x - sn * p.y, place.y + sn * p.x + c * p.y});
  return out;
}

// world points -> the frame of a sensor at `pose`.
std::vector<Point2D> to_frame(const std::vector<Point2D>& world, const Pose2D& pose) {
  std::vector<Point2D> out;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (const Point2D& p : world) {
    const double dx = p.x - pose.x, dy = p.y - pose.y;
    out.push_back({c * dx + s * dy, -s * dx + c * dy});
  }
  return out;
}

// A room turned 0.3 rad in the world: its walls cross the field's lattice at every offset.
const Pose2D kTurned{0.37, -0.21, 0.3};

TEST(LikelihoodField, RefinementRecoversAKnownOffset) {
  const LikelihoodField field(room_outline(0.0, kTurned));
  // The sensor's points are sampled half a centimetre off the wall points; the start is
  // 13 mm, 21 mm and 0.23 deg off.
  const Pose2D truth{1.013, 1.521, 0.004};
  const Pose2D start{1.0, 1.5, 0.0};
  const std::vector<Point2D> pts = to_frame(room_outline(0.005, kTurned), truth);
  const FieldRefinement r = refine_on_field(field, pts, start);
  // The last lattice steps 1.5 mm / 0.0003 rad.
  EXPECT_NEAR(r.pose.x, truth.x, 0.002);
  EXPECT_NEAR(r.pose.y, truth.y, 0.002);
  EXPECT_NEAR(r.pose.theta, truth.theta, 0.0005);
  EXPECT_GT(r.score, 0.9);
  EXPECT_GT(r.score, field.score(pts, start));
}

TEST(LikelihoodField, RefinementFromTheTruthStaysThere) {
  const LikelihoodField field(room_outline(0.0, kTurned));
  const Pose2D truth{1.5, 0.7, -0.3};
  const std::vector<Point2D> pts = to_frame(room_outline(0.005, kTurned), truth);
  const FieldRefinement r = refine_on_field(field, pts, truth);
  EXPECT_NEAR(r.pose.x, truth.x, 0.002);
  EXPECT_NEAR(r.pose.y, truth.y, 0.002);
  EXPECT_NEAR(r.pose.theta, truth.theta, 0.0005);
}

TEST(LikelihoodField, RefinementOnLatticeAlignedWallsIsWithinHalfANode) {
  // Walls parallel to the lattice: a bilinear field's maximum across such a wall lies on a
  // node line, so the refinement places the walls on the nearest nodes (up to half a
  // node, 12.5 mm, off), not within its 1.5 mm step.
  const LikelihoodField field(room_outline(0.0, {0.0, 0.0, 0.0}));
  const Pose2D truth{2.013, 1.021, 0.004};
  const std::vector<Point2D> pts = to_frame(room_outline(0.005, {0.0, 0.0, 0.0}), truth);
  const FieldRefinement r = refine_on_field(field, pts, {2.0, 1.0, 0.0});
  EXPECT_NEAR(r.pose.x, truth.x, 0.0125 + 0.0015);
  EXPECT_NEAR(r.pose.y, truth.y, 0.0125 + 0.0015);
  EXPECT_NEAR(r.pose.theta, truth.theta, 0.0005);
}

TEST(LikelihoodField, RejectsBadOptions) {
  FieldRefinementOptions o;
  o.sigma = 0.0;
  EXPECT_THROW(LikelihoodField({{0.0, 0.0}}, o), std::invalid_argument);
  o = {};
  o.node_spacing = std::nan("");
  EXPECT_THROW(LikelihoodField({{0.0, 0.0}}, o), std::invalid_argument);
  o = {};
  o.stride = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace sensornet::fusion

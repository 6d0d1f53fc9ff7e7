// Synthetic ICP tests: a room outline and a corridor, displaced by known transforms.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/registration/icp.hpp"

namespace sensornet::registration {
namespace {

using geometry::inverse;
using geometry::transform;
using geometry::wrap_angle;

void add_wall(std::vector<Point2D>& pts, Point2D a, Point2D b, double step, double offset = 0.0) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  for (double s = offset; s < len; s += step) {
    const double t = s / len;
    pts.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
  }
}

// A 6 m x 4 m room, not centred on the sensor, points every 5 cm.
std::vector<Point2D> room(double offset = 0.0) {
  std::vector<Point2D> pts;
  const Point2D c0{-2.0, -1.5}, c1{4.0, -1.5}, c2{4.0, 2.5}, c3{-2.0, 2.5};
  add_wall(pts, c0, c1, 0.05, offset);
  add_wall(pts, c1, c2, 0.05, offset);
  add_wall(pts, c2, c3, 0.05, offset);
  add_wall(pts, c3, c0, 0.05, offset);
  return pts;
}

std::vector<Point2D> corridor() {
  std::vector<Point2D> pts;
  add_wall(pts, {-5.0, -1.0}, {5.0, -1.0}, 0.05);
  add_wall(pts, {-5.0, 1.0}, {5.0, 1.0}, 0.05);
  return pts;
}

// The source as seen from a frame displaced by `truth`: transform(truth, source) = target.
std::vector<Point2D> displaced(const std::vector<Point2D>& target, const Pose2D& truth) {
  std::vector<Point2D> src;
  const Pose2D inv = inverse(truth);
  for (const auto& p : target) src.push_back(transform(inv, p));
  return src;
}

void expect_pose_near(const Pose2D& got, const Pose2D& want, double tol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(wrap_angle(got.theta - want.theta), 0.0, tol);
}

TEST(IcpOptions, ValidationNamesTheField) {
  const auto message = [](const IcpOptions& o) {
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(IcpOptions{}), "");
  IcpOptions o;
  o.max_iterations = 0;
  EXPECT_NE(message(o).find("max_iterations"), std::string::npos);
  o = {};
  o.trim_fraction = 1.5;
  EXPECT_NE(message(o).find("trim_fraction"), std::string::npos);
  o = {};
  o.min_correspondence_distance = 1.0;  // above the start of the schedule
  EXPECT_NE(message(o).find("max_correspondence_distance"), std::string::npos);
  o = {};
  o.kernel_scale = -1.0;
  EXPECT_NE(message(o).find("kernel_scale"), std::string::npos);
  o = {};
  o.rotation_search.histogram_bins = 2;
  EXPECT_NE(message(o).find("rotation_search.histogram_bins"), std::string::npos);
  EXPECT_THROW(icp_point_to_line(room(), room(), {}, o), std::invalid_argument);
}

TEST(Icp, TooFewPointsIsNotConverged) {
  const std::vector<Point2D> few{{0, 0}, {1, 0}};
  const auto r = icp_point_to_line(few, room(), {0.1, 0.2, 0.3});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.pose, (Pose2D{0.1, 0.2, 0.3}));
}

TEST(Icp, NormalsOfAWallArePerpendicularToIt) {
  const auto pts = room();
  const auto n = estimate_normals(pts);
  // Point 20 lies mid-way on the bottom wall (y = -1.5): normal along +-y.
  ASSERT_TRUE(n.valid[20]);
  EXPECT_NEAR(std::abs(n.normals[20].y), 1.0, 1e-12);
  // The corner point sees both walls: rejected.
  EXPECT_FALSE(n.valid[0]);
}

// The same room with the points at seeded uniform random positions along the walls (no
// regular lattice, like a real scan's uneven spacing).
std::vector<Point2D> random_room(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Point2D c[4] = {{-2.0, -1.5}, {4.0, -1.5}, {4.0, 2.5}, {-2.0, 2.5}};
  std::vector<Point2D> pts;
  for (int w = 0; w < 4; ++w) {
    const Point2D a = c[w], b = c[(w + 1) % 4];
    const int n = static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / 0.05);
    for (int i = 0; i < n; ++i) {
      const double t = u(rng);
      pts.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  }
  return pts;
}

TEST(Icp, RoomRecoveredPointToLineFewerIterationsThanPointToPoint) {
  const auto target = random_room(5);
  const Pose2D truth{0.15, -0.1, 0.1};
  const auto source = displaced(target, truth);

  IcpOptions pl;
  pl.max_iterations = 300;
  const auto r_pl = icp_point_to_line(source, target, {}, pl);
  ASSERT_TRUE(r_pl.converged);
  expect_pose_near(r_pl.pose, truth, 1e-6);
  EXPECT_LT(r_pl.rms_error, 1e-6);

  IcpOptions pp = pl;
  pp.metric = IcpMetric::kPointToPoint;
  const auto r_pp = icp_point_to_line(source, target, {}, pp);
  ASSERT_TRUE(r_pp.converged);
  expect_pose_near(r_pp.pose, truth, 1e-6);

  // Measured: point-to-line 5, point-to-point 19.
  std::printf("room: point-to-line %d iterations, point-to-point %d iterations\n", r_pl.iterations,
              r_pp.iterations);
  EXPECT_LT(r_pl.iterations, r_pp.iterations);
  EXPECT_GT(r_pl.degeneracy, 0.05);
}

TEST(Icp, RegularLatticeTrapsPointToPointNotPointToLine) {
  // Points every 5 cm and the same displacement: point-to-point stops in a local minimum
  // where every point pairs with a lattice neighbour (measured: 6 cm, 0.06 rad off);
  // point-to-line slides along the walls and recovers the truth.
  const auto target = room();
  const Pose2D truth{0.15, -0.1, 0.1};
  const auto source = displaced(target, truth);
  const auto r_pl = icp_point_to_line(source, target, {});
  ASSERT_TRUE(r_pl.converged);
  expect_pose_near(r_pl.pose, truth, 1e-6);
  IcpOptions pp;
  pp.metric = IcpMetric::kPointToPoint;
  const auto r_pp = icp_point_to_line(source, target, {}, pp);
  EXPECT_GT(std::hypot(r_pp.pose.x - truth.x, r_pp.pose.y - truth.y), 1e-2);
}

TEST(Icp, RoomSampledDifferentlyPointToLine) {
  // Source points fall between the target points: only the point-to-line metric can be
  // exact here (point-to-point has a residual of half the spacing).
  const auto target = room();
  const Pose2D truth{-0.12, 0.08, -0.15};
  const auto source = displaced(room(0.025), truth);
  const auto r = icp_point_to_line(source, target, {});
  ASSERT_TRUE(r.converged);
  expect_pose_near(r.pose, truth, 1e-6);
}

TEST(Icp, RobustToOutliers) {
  const auto target = room();
  const Pose2D truth{0.1, 0.1, -0.08};
  auto source = displaced(target, truth);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 40; ++i) source.push_back({u(rng), u(rng)});  // clutter inside
  // 10 % clutter: the robust kernel alone leaves a bias from the clutter points near the
  // walls (measured 0.3 mm Huber, 0.2 mm Cauchy); trimming down to the floor removes them.
  for (const auto kernel : {RobustKernel::kHuber, RobustKernel::kCauchy}) {
    IcpOptions o;
    o.kernel = kernel;
    const auto r = icp_point_to_line(source, target, {}, o);
    EXPECT_TRUE(r.converged);
    expect_pose_near(r.pose, truth, 1e-3);
    o.trim_fraction_at_floor = 0.9;
    const auto trimmed = icp_point_to_line(source, target, {}, o);
    EXPECT_TRUE(trimmed.converged);
    expect_pose_near(trimmed.pose, truth, 1e-4);
  }
}

TEST(Icp, CorridorIsFlaggedDegenerate) {
  const auto target = corridor();
  const Pose2D truth{0.0, 0.05, 0.02};
  const auto source = displaced(target, truth);
  const auto r = icp_point_to_line(source, target, {});
  // The lateral offset and the heading are observable, the position along the axis is not.
  EXPECT_NEAR(r.pose.y, truth.y, 1e-6);
  EXPECT_NEAR(r.pose.theta, truth.theta, 1e-6);
  EXPECT_LT(r.degeneracy, 1e-6);
  EXPECT_GE(r.covariance[0], 1e5);  // unconstrained along x

  const auto room_target = room();
  const auto room_r = icp_point_to_line(displaced(room_target, truth), room_target, {});
  EXPECT_GT(room_r.degeneracy, 0.05);
  EXPECT_LT(room_r.covariance[0], 1e-6);
  std::printf("degeneracy: corridor %.3g, room %.3g\n", r.degeneracy, room_r.degeneracy);
}

// The prior of IcpOptions::prior_information (Zhang et al. 2016 remapping): along a
// corridor whose only hold on the axis is a short end wall, a prior stronger than that wall
// keeps the axis where the prior put it; across the corridor and in heading the points
// decide. Without the prior the end wall pulls the pose to the truth along the axis too.
TEST(IcpPrior, DegenerateDirectionStaysAtThePrior) {
  auto target = corridor();
  add_wall(target, {5.0, -1.0}, {5.0, 1.0}, 0.1);  // 20 points: a weak hold on x
  const Pose2D truth{0.0, 0.05, 0.02};
  const auto source = displaced(target, truth);
  const Pose2D initial{0.12, 0.0, 0.0};
  IcpOptions plain;
  const auto free = icp_point_to_line(source, target, initial, plain);
  EXPECT_NEAR(free.pose.x, truth.x, 1e-3);

  IcpOptions with_prior = plain;
  // 100 units of J^T W J per axis: above the end wall's 20 (one per point, normal along
  // x), below the 400 of the side walls across the axis.
  with_prior.prior_information = {100, 0, 0, 0, 100, 0, 0, 0, 100};
  const auto r = icp_point_to_line(source, target, initial, with_prior);
  EXPECT_NEAR(r.pose.x, initial.x, 1e-3);
  EXPECT_NEAR(r.pose.y, truth.y, 2e-3);
  EXPECT_NEAR(r.pose.theta, truth.theta, 1e-3);
  std::printf("corridor with prior: %.4f %.4f %.4f (free %.4f)\n", r.pose.x, r.pose.y, r.pose.theta,
              free.pose.x);
}

// Where the points constrain every direction more than the prior, the prior changes nothing:
// the same pose bits as without it, however far the prior's mean (the initial pose) is.
TEST(IcpPrior, ConstrainedMatchIgnoresThePrior) {
  const auto target = room();
  const Pose2D truth{0.1, -0.05, 0.03};
  const auto source = displaced(target, truth);
  IcpOptions plain;
  IcpOptions with_prior = plain;
  with_prior.prior_information = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const auto a = icp_point_to_line(source, target, {}, plain);
  const auto b = icp_point_to_line(source, target, {}, with_prior);
  expect_pose_near(a.pose, truth, 1e-6);
  EXPECT_EQ(a.pose.x, b.pose.x);
  EXPECT_EQ(a.pose.y, b.pose.y);
  EXPECT_EQ(a.pose.theta, b.pose.theta);
  EXPECT_EQ(a.inliers, b.inliers);
}

TEST(IcpPrior, InvalidPriorsAreRefusedByName) {
  IcpOptions o;
  o.prior_information = {1, 0.5, 0, 0, 1, 0, 0, 0, 1};  // not symmetric
  EXPECT_THROW(
      {
        try {
          o.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("prior_information"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  o.prior_information = {1, 0, 0, 0, 0, 0, 0, 0, 1};  // singular: no prior in y
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.prior_information = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_NO_THROW(o.validate());
  o.metric = IcpMetric::kPointToPoint;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// A target grown point by point (as a submap grows) matches exactly like the target built
// at once and like the plain vector call: same pose bits, same inliers, same normals.
TEST(IcpTarget, GrownTargetMatchesLikeTheWholeOne) {
  const auto target = room();
  const Pose2D truth{0.12, -0.08, 0.05};
  const auto source = displaced(target, truth);
  const IcpOptions options;
  IcpTarget grown(std::vector<Point2D>(target.begin(), target.begin() + 10), options);
  // Runs in between fit normals that later additions must refit.
  (void)icp_point_to_line(source, grown, {}, options);
  for (std::size_t i = 10; i < target.size(); i += 7) {
    const auto end = std::min(target.size(), i + 7);
    grown.add(std::vector<Point2D>(target.begin() + static_cast<std::ptrdiff_t>(i),
                                   target.begin() + static_cast<std::ptrdiff_t>(end)));
    if (i % 70 == 10) (void)icp_point_to_line(source, grown, {}, options);
  }
  const IcpTarget whole(target, options);
  const IcpResult a = icp_point_to_line(source, target, {}, options);
  const IcpResult b = icp_point_to_line(source, whole, {}, options);
  const IcpResult c = icp_point_to_line(source, grown, {}, options);
  for (const IcpResult* r : {&b, &c}) {
    EXPECT_EQ(r->pose.x, a.pose.x);
    EXPECT_EQ(r->pose.y, a.pose.y);
    EXPECT_EQ(r->pose.theta, a.pose.theta);
    EXPECT_EQ(r->inliers, a.inliers);
    EXPECT_EQ(r->iterations, a.iterations);
  }
  expect_pose_near(a.pose, truth, 0.01);
  const PointNormals all = estimate_normals(target, options);
  const PointNormals& n = grown.normals();
  ASSERT_EQ(n.normals.size(), all.normals.size());
  for (std::size_t i = 0; i < all.normals.size(); ++i) {
    ASSERT_EQ(n.valid[i], all.valid[i]) << i;
    EXPECT_EQ(n.normals[i].x, all.normals[i].x) << i;
    EXPECT_EQ(n.normals[i].y, all.normals[i].y) << i;
  }
}

TEST(IcpTarget, OptionsMustMatchTheTargets) {
  IcpOptions options;
  const IcpTarget target(room(), options);
  options.normal_radius = 0.2;
  try {
    (void)icp_point_to_line(room(), target, {}, options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("normal_"), std::string::npos) << e.what();
  }
}

// The likelihood is 1 where every source point sits on a target point, exp(-d^2 / 2
// sigma^2) where each sits d off, 0 beyond three sigmas: the correlative score of a pose,
// whatever ICP says of it.
TEST(IcpTarget, LikelihoodScoresHowWellTheSourceLiesOnTheTarget) {
  const IcpTarget target(room(), IcpOptions{});
  const auto source = room();
  EXPECT_DOUBLE_EQ(target.likelihood(source, {}, 0.05), 1.0);
  // Shifted 2 cm along y: the points of the x walls lie 2 cm off them, those of the y
  // walls 2 cm from their neighbours along them (points every 5 cm).
  EXPECT_NEAR(target.likelihood(source, {0.0, 0.02, 0.0}, 0.05), std::exp(-0.5 * 0.16), 0.01);
  // Far off: nothing within three sigmas.
  EXPECT_DOUBLE_EQ(target.likelihood(source, {20.0, 20.0, 0.0}, 0.05), 0.0);
  EXPECT_DOUBLE_EQ(target.likelihood({}, {}, 0.05), 0.0);
  EXPECT_THROW((void)target.likelihood(source, {}, 0.0), std::invalid_argument);
  // A rotation by a few degrees scores below the true pose: what the back end's heading
  // starts are told apart by.
  EXPECT_LT(target.likelihood(source, {0.0, 0.0, 0.05}, 0.05), 0.5);
}

TEST(Icp, CovarianceGrowsWithNoise) {
  const auto target = room();
  const Pose2D truth{0.05, -0.05, 0.05};
  auto source = displaced(room(0.025), truth);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& p : source) p = {p.x + noise(rng), p.y + noise(rng)};
  const auto r = icp_point_to_line(source, target, {});
  EXPECT_TRUE(r.converged);
  expect_pose_near(r.pose, truth, 5e-3);
  EXPECT_GT(r.covariance[0], 0.0);
  EXPECT_GT(r.covariance[4], 0.0);
  EXPECT_GT(r.covariance[8], 0.0);
  // Within a factor of a few of the actual error scale: sigma_x ~ 1 cm / sqrt(#points/4).
  EXPECT_LT(std::sqrt(r.covariance[0]), 5e-3);
  EXPECT_NEAR(r.rms_error, 0.01, 0.004);
}

}  // namespace
}  // namespace sensornet::registration

// icp_pcl (PCL's ICP, point-to-plane ICP and GICP as an alternate backend): a synthetic
// room with a known small offset, option validation, degenerate inputs, and a subset of
// the csm protocol (every 10th scan x 5 trials = 390 trials, the generator of
// csm_protocol.hpp) on which each variant must keep the success rate it was measured at,
// and ours must do at least as well as every PCL variant (why ours is the default).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <vector>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/registration/icp.hpp"
#include "sensornet/registration/pcl_icp.hpp"
#include "sensornet/testing/csm_protocol.hpp"

namespace sensornet::registration {
namespace {

namespace csm = testing::csm;

constexpr double kPi = 3.14159265358979323846;

struct Segment {
  Point2D a, b;
};

// An 8 m x 6 m room with a 1 m x 0.6 m box and a wall stub (no symmetry), seen by a
// 360-degree laser at (-1, -0.5) with 720 beams: the sampling is irregular like a real
// scan's (a regular grid of points on the walls has local minima one spacing apart).
std::vector<Point2D> room() {
  const std::vector<Segment> walls = {
      {{-4, -3}, {4, -3}},    {{4, -3}, {4, 3}},    {{4, 3}, {-4, 3}},
      {{-4, 3}, {-4, -3}},    {{1, -2}, {2, -2}},   {{2, -2}, {2, -1.4}},
      {{2, -1.4}, {1, -1.4}}, {{1, -1.4}, {1, -2}}, {{-2, 3}, {-2, 1.5}}};
  const Point2D origin{-1.0, -0.5};
  std::vector<Point2D> pts;
  for (int i = 0; i < 720; ++i) {
    const double a = 2.0 * kPi * static_cast<double>(i) / 720.0;
    const double dx = std::cos(a), dy = std::sin(a);
    double best = 1e9;
    for (const auto& w : walls) {
      // origin + t d = w.a + u (w.b - w.a), t > 0, u in [0, 1].
      const double ex = w.b.x - w.a.x, ey = w.b.y - w.a.y;
      const double den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double ox = w.a.x - origin.x, oy = w.a.y - origin.y;
      const double t = (ox * ey - oy * ex) / den;
      const double u = (ox * dy - oy * dx) / den;
      if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
    }
    if (best < 1e8) pts.push_back({origin.x + best * dx, origin.y + best * dy});
  }
  return pts;
}

class PclVariants : public ::testing::TestWithParam<PclVariant> {};

// A small known offset (10 cm, -5 cm, 5 deg) is recovered within 1 mm and 1 mrad.
TEST_P(PclVariants, RecoversSmallOffsetInSyntheticRoom) {
  const auto target = room();
  const Pose2D truth{0.10, -0.05, 5.0 * kPi / 180.0};
  const auto source = csm::displaced(target, truth);
  PclIcpOptions options;
  options.variant = GetParam();
  const auto r = icp_pcl(source, target, {}, options);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.pose.x, truth.x, 1e-3);
  EXPECT_NEAR(r.pose.y, truth.y, 1e-3);
  EXPECT_NEAR(r.pose.theta, truth.theta, 1e-3);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GT(r.inliers, source.size() * 9 / 10);
  EXPECT_LT(r.rms_error, 1e-3);
}

// The same offset given as the initial pose: nothing to do, the result stays there.
TEST_P(PclVariants, StartsFromTheInitialPose) {
  const auto target = room();
  const Pose2D truth{0.3, 0.2, -0.2};
  const auto source = csm::displaced(target, truth);
  PclIcpOptions options;
  options.variant = GetParam();
  const auto r = icp_pcl(source, target, truth, options);
  EXPECT_NEAR(r.pose.x, truth.x, 1e-3);
  EXPECT_NEAR(r.pose.y, truth.y, 1e-3);
  EXPECT_NEAR(r.pose.theta, truth.theta, 1e-3);
}

TEST_P(PclVariants, TooFewPointsGiveInitialPoseNotConverged) {
  PclIcpOptions options;
  options.variant = GetParam();
  const Pose2D initial{1.0, 2.0, 0.5};
  const auto r = icp_pcl({{0, 0}, {1, 0}}, room(), initial, options);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.pose, initial);
  EXPECT_FALSE(icp_pcl(room(), {}, initial, options).converged);
}

INSTANTIATE_TEST_SUITE_P(All, PclVariants,
                         ::testing::Values(PclVariant::kIcp, PclVariant::kIcpPointToPlane,
                                           PclVariant::kGicp),
                         [](const ::testing::TestParamInfo<PclVariant>& param_info) {
                           switch (param_info.param) {
                             case PclVariant::kIcp: return std::string("Icp");
                             case PclVariant::kIcpPointToPlane: return std::string("PointToPlane");
                             case PclVariant::kGicp: return std::string("Gicp");
                           }
                           return std::string("Unknown");
                         });

TEST(PclIcpOptions, ValidateNamesTheField) {
  auto expect_invalid = [](PclIcpOptions o, const char* field) {
    try {
      o.validate();
      ADD_FAILURE() << "no exception for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  PclIcpOptions o;
  EXPECT_NO_THROW(o.validate());
  o.max_iterations = 0;
  expect_invalid(o, "max_iterations");
  o = {};
  o.max_correspondence_distance = 0.0;
  expect_invalid(o, "max_correspondence_distance");
  o = {};
  o.rotation_epsilon = 1.0;
  expect_invalid(o, "rotation_epsilon");
  o = {};
  o.gicp_epsilon = 0.0;
  expect_invalid(o, "gicp_epsilon");
  o = {};
  o.normal_neighbours = 2;
  expect_invalid(o, "normal_neighbours");
  o = {};
  o.transformation_epsilon = -1.0;
  EXPECT_THROW(icp_pcl(room(), room(), {}, o), std::invalid_argument);
}

TEST(PclIcpOptions, VariantNames) {
  EXPECT_STREQ(to_string(PclVariant::kIcp), "icp");
  EXPECT_STREQ(to_string(PclVariant::kIcpPointToPlane), "icp-point-to-plane");
  EXPECT_STREQ(to_string(PclVariant::kGicp), "gicp");
}

// csm protocol subset. The PCL variants run with a 5 m correspondence distance (as
// sensornet-icp-bench); they have no rotation search, so their failures are mostly the
// larger rotations. Thresholds: the measured rate minus about 2 points.
class PclCsmSubset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto log = csm::log_path(SENSORNET_DATA_DIR);
    if (!std::filesystem::exists(log)) return;
    scans_ = new std::vector<std::vector<Point2D>>(csm::read_scans(log));
  }
  static void TearDownTestSuite() {
    delete scans_;
    scans_ = nullptr;
  }
  void SetUp() override {
    ASSERT_NE(scans_, nullptr) << "missing " << csm::log_path(SENSORNET_DATA_DIR);
    ASSERT_EQ(scans_->size(), 778U);
  }

  template <class Match>
  static double success_rate(const char* label, Match&& match) {
    const auto trials = csm::make_trials(scans_->size(), 10, 5);
    std::size_t ok = 0;
    for (const auto& trial : trials) {
      const auto& target = (*scans_)[trial.scan];
      const auto r = match(csm::displaced(target, trial.truth), target);
      if (csm::error(r.pose, trial.truth).success()) ++ok;
    }
    const double rate = 100.0 * static_cast<double>(ok) / static_cast<double>(trials.size());
    std::printf("csm subset (every 10th scan x 5), %s: %zu / %zu = %.2f %%\n", label, ok,
                trials.size(), rate);
    return rate;
  }

  // Computed once per variant (the comparison test reuses them).
  static double pcl_rate(PclVariant variant) {
    static std::map<PclVariant, double> cache;
    if (const auto it = cache.find(variant); it != cache.end()) return it->second;
    PclIcpOptions o;
    o.variant = variant;
    o.max_correspondence_distance = 5.0;
    return cache[variant] = success_rate(to_string(variant), [&](const auto& s, const auto& t) {
             return icp_pcl(s, t, {}, o);
           });
  }

  static double ours_rate() {
    IcpOptions o;
    o.rotation_search.enabled = true;
    o.trim_fraction = 1.0;
    return success_rate(
        "ours", [&](const auto& s, const auto& t) { return icp_point_to_line(s, t, {}, o); });
  }

  static std::vector<std::vector<Point2D>>* scans_;
};
std::vector<std::vector<Point2D>>* PclCsmSubset::scans_ = nullptr;

// Measured (RelWithDebInfo, Debian 12's PCL 1.13): ICP 338 / 390 = 86.67 %,
// point-to-plane 356 / 390 = 91.28 %, GICP 367 / 390 = 94.10 %; ours 390 / 390.
TEST_F(PclCsmSubset, PclIcp) { EXPECT_GE(pcl_rate(PclVariant::kIcp), 84.5); }
TEST_F(PclCsmSubset, PclPointToPlane) { EXPECT_GE(pcl_rate(PclVariant::kIcpPointToPlane), 89.0); }
TEST_F(PclCsmSubset, PclGicp) { EXPECT_GE(pcl_rate(PclVariant::kGicp), 92.0); }

// Ours (the default backend) against the best PCL variant on the same trials.
TEST_F(PclCsmSubset, OursAtLeastAsAccurateAsEveryPclVariant) {
  const double ours = ours_rate();
  EXPECT_GE(ours, 99.5);
  for (auto v : {PclVariant::kIcp, PclVariant::kIcpPointToPlane, PclVariant::kGicp}) {
    EXPECT_GE(ours, pcl_rate(v)) << to_string(v);
  }
}

}  // namespace
}  // namespace sensornet::registration

// BackendOptions::validate names the bad field; the back end refuses bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sensornet/backend/submap_backend.hpp"

namespace sensornet::backend {
namespace {

std::string error_of(const BackendOptions& o) {
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BackendOptions, DefaultsAreValid) { EXPECT_NO_THROW(BackendOptions{}.validate()); }

TEST(BackendOptions, BadFieldsAreNamed) {
  BackendOptions o;
  o.resolution = 0.0;
  EXPECT_NE(error_of(o).find("resolution"), std::string::npos);
  o = {};
  o.max_range = o.resolution;
  EXPECT_NE(error_of(o).find("max_range"), std::string::npos);
  o = {};
  o.window_xy_max = o.window_xy_base / 2;
  EXPECT_NE(error_of(o).find("window_xy_max"), std::string::npos);
  o = {};
  o.closure_min_score = 1.5;
  EXPECT_NE(error_of(o).find("closure_min_score"), std::string::npos);
  o = {};
  o.search_min_score = o.closure_min_score + 0.1;
  EXPECT_NE(error_of(o).find("search_min_score"), std::string::npos);
  o = {};
  o.local_heading_slip = -1.0;
  EXPECT_NE(error_of(o).find("local_heading_slip"), std::string::npos);
  o.local_heading_slip = std::nan("");
  EXPECT_NE(error_of(o).find("local_heading_slip"), std::string::npos);
  o = {};
  o.node_travel = -0.1;
  EXPECT_NE(error_of(o).find("node_travel"), std::string::npos);
  o = {};
  o.motion_min_sigma = 0.0;
  EXPECT_NE(error_of(o).find("motion_min_sigma"), std::string::npos);
  o = {};
  o.motion_sigma_per_metre = std::nan("");
  EXPECT_NE(error_of(o).find("motion_sigma_per_metre"), std::string::npos);
  o = {};
  o.gnc_scale_factors = {5.0, 20.0, 1.0};
  EXPECT_NE(error_of(o).find("decreasing"), std::string::npos);
  o = {};
  o.search_partitions = 0;
  EXPECT_NE(error_of(o).find("search_partitions"), std::string::npos);
  o = {};
  o.optimize_every_closures = 0;
  EXPECT_NE(error_of(o).find("optimize_every_closures"), std::string::npos);
  o = {};
  o.points_per_independent = 0.5;
  EXPECT_NE(error_of(o).find("points_per_independent"), std::string::npos);
  o = {};
  o.closure_loss_scale = -1.0;
  EXPECT_NE(error_of(o).find("closure_loss_scale"), std::string::npos);
  o = {};
  o.gnc_scale_factors = {10.0, 2.0};
  EXPECT_NE(error_of(o).find("gnc_scale_factors"), std::string::npos);
  o = {};
  o.final_outlier_rounds = -1;
  EXPECT_NE(error_of(o).find("final_outlier_rounds"), std::string::npos);
  o = {};
  o.resolution = 0.0;
  EXPECT_THROW(SubmapBackend{o}, std::invalid_argument);
}

TEST(SubmapBackend, RejectsBadInput) {
  SubmapBackend backend{BackendOptions{}};
  FrontEndScan scan;
  scan.ray_ends = {{1.0, 0.0}};
  EXPECT_THROW(backend.add_scan(scan), std::invalid_argument);  // no hit flag
  scan.hit = {1};
  backend.add_scan(scan);
  EXPECT_THROW(backend.add_closure(1, 0, {}), std::out_of_range);
  EXPECT_THROW(backend.add_closure(0, 1, {}), std::out_of_range);
  backend.finish();
  EXPECT_THROW(backend.add_scan(scan), std::invalid_argument);
  ASSERT_EQ(backend.trajectory().size(), 1U);
  EXPECT_EQ(backend.trajectory()[0].pose, (Pose2D{0.0, 0.0, 0.0}));
  EXPECT_EQ(backend.map().header.frame_id, "map");
}

}  // namespace
}  // namespace sensornet::backend

// FusionDriver without DDS: plain messages in, on a message clock (seconds of log time);
// malformed inputs are rejected, counted and named in the status, and the driver carries
// on; steps, global maps and statuses fall due at the configured rates.

#include "sensornet/fusion_server/fusion_driver.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "driver_test_support.hpp"
#include "sensornet/fusion/fusion_state_store.hpp"

namespace sensornet::fusion_server {
namespace {

using testing_support::counter;
using testing_support::setup;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kT0 = 1000.0;  // message time at start

FusionServerOptions options() {
  FusionServerOptions o;  // step 2 Hz, global map 1 Hz, status 1 Hz; no state or output dir
  return o;
}

OccupancyGrid grid(const std::string& id) {
  OccupancyGrid g;
  g.map_id = id;
  g.resolution = 0.05;
  g.width = 40;
  g.height = 30;
  g.origin = {-1.0, -0.75, 0.0};
  g.data.assign(std::size_t{40} * 30, OccupancyGrid::kFree);
  for (uint32_t x = 0; x < 40; ++x) g.data[x] = OccupancyGrid::kOccupied;  // a wall
  return g;
}

TEST(FusionDriver, StatusAtStartNamesNoErrorAndCountsNothing) {
  FusionDriver d(options(), setup(), kT0);
  EXPECT_EQ(d.next_due(), kT0);
  const FusionOutputs out = d.tick(kT0, Time::from_seconds(kT0));
  ASSERT_TRUE(out.status.has_value());
  EXPECT_EQ(out.status->node_id, "fusion_server");
  EXPECT_EQ(out.status->vendor, "none");
  EXPECT_EQ(out.status->uptime_s, 0.0);
  EXPECT_EQ(out.status->health, HealthLevel::kOk);
  EXPECT_EQ(out.status->last_error, "");
  EXPECT_EQ(out.status->header.stamp, Time::from_seconds(kT0));
  EXPECT_EQ(counter(*out.status, "rejected_inputs"), 0U);
  EXPECT_EQ(counter(*out.status, "sensors"), 0U);
  EXPECT_FALSE(out.global_map.has_value());  // no robot map yet
  EXPECT_TRUE(out.estimates.empty());
}

struct BadMap {
  const char* what;
  void (*spoil)(OccupancyGrid&);
  const char* field;  // what the error must name
};

class FusionDriverBadMap : public ::testing::TestWithParam<BadMap> {};

TEST_P(FusionDriverBadMap, IsRejectedNamedAndTheDriverCarriesOn) {
  FusionDriver d(options(), setup(), kT0);
  OccupancyGrid bad = grid("s1");
  GetParam().spoil(bad);
  d.on_local_map(bad, kT0);
  EXPECT_EQ(d.rejected_inputs(), 1U);
  EXPECT_EQ(d.core().sensors().count("s1"), 0U);  // never passed on
  // The robot map gets the same checks.
  OccupancyGrid bad_robot = grid("robot");
  GetParam().spoil(bad_robot);
  d.on_robot_map(bad_robot, kT0);
  EXPECT_EQ(d.rejected_inputs(), 2U);
  EXPECT_EQ(d.core().robot_map(), nullptr);
  const FusionOutputs out = d.tick(kT0, Time::from_seconds(kT0));
  ASSERT_TRUE(out.status.has_value());
  EXPECT_EQ(out.status->health, HealthLevel::kWarn);
  EXPECT_EQ(counter(*out.status, "rejected_inputs"), 2U);
  EXPECT_NE(out.status->last_error.find("robot"), std::string::npos) << out.status->last_error;
  EXPECT_NE(out.status->last_error.find(GetParam().field), std::string::npos)
      << out.status->last_error;
  // Good maps after it are taken.
  d.on_local_map(grid("s1"), kT0 + 0.1);
  d.on_robot_map(grid("robot"), kT0 + 0.1);
  EXPECT_EQ(d.rejected_inputs(), 2U);
  EXPECT_EQ(d.core().sensors().count("s1"), 1U);
  ASSERT_NE(d.core().robot_map(), nullptr);
  EXPECT_EQ(d.core().robot_map_version(), 1U);
}

INSTANTIATE_TEST_SUITE_P(
    Maps, FusionDriverBadMap,
    ::testing::Values(
        BadMap{"nan_resolution", [](OccupancyGrid& g) { g.resolution = kNaN; }, "resolution"},
        BadMap{"zero_resolution", [](OccupancyGrid& g) { g.resolution = 0.0; }, "resolution"},
        BadMap{"negative_resolution", [](OccupancyGrid& g) { g.resolution = -0.05; }, "resolution"},
        BadMap{"inf_resolution",
               [](OccupancyGrid& g) { g.resolution = std::numeric_limits<double>::infinity(); },
               "resolution"},
        BadMap{"nan_origin_x", [](OccupancyGrid& g) { g.origin.x = kNaN; }, "origin"},
        BadMap{"inf_origin_y",
               [](OccupancyGrid& g) { g.origin.y = -std::numeric_limits<double>::infinity(); },
               "origin"},
        BadMap{"nan_origin_theta", [](OccupancyGrid& g) { g.origin.theta = kNaN; }, "origin"},
        BadMap{"cells_missing", [](OccupancyGrid& g) { g.data.pop_back(); }, "cells"},
        BadMap{"zero_width", [](OccupancyGrid& g) { g.width = 0; }, "empty"}),
    [](const auto& p) { return std::string(p.param.what); });

TEST(FusionDriver, MapWithoutIdIsRejected) {
  FusionDriver d(options(), setup(), kT0);
  d.on_local_map(grid(""), kT0);
  EXPECT_EQ(d.rejected_inputs(), 1U);
  EXPECT_TRUE(d.core().sensors().empty());
}

TEST(FusionDriver, AnotherRobotsMapIsIgnoredNotRejected) {
  FusionDriver d(options(), setup(), kT0);
  d.on_robot_map(grid("other_robot"), kT0);
  EXPECT_EQ(d.rejected_inputs(), 0U);
  EXPECT_EQ(d.core().robot_map(), nullptr);
}

LaserScan scan(const std::string& id) {
  LaserScan s;
  s.header.stamp = Time::from_seconds(kT0);
  s.sensor_id = id;
  s.angle_min = -1.0F;
  s.angle_increment = 0.01F;
  s.range_min = 0.02F;
  s.range_max = 5.6F;
  s.ranges.assign(200, 2.0F);
  return s;
}

TEST(FusionDriver, ScanChecks) {
  FusionDriver d(options(), setup(), kT0);
  LaserScan s = scan("s1");
  s.ranges[17] = std::numeric_limits<float>::quiet_NaN();
  d.on_scan(s, kT0);
  EXPECT_EQ(d.rejected_inputs(), 1U);
  const auto first = d.tick(kT0, Time::from_seconds(kT0));
  ASSERT_TRUE(first.status.has_value());
  EXPECT_NE(first.status->last_error.find("NaN"), std::string::npos) << first.status->last_error;
  s = scan("s1");
  s.angle_increment = 0.0F;
  d.on_scan(s, kT0);
  EXPECT_EQ(d.rejected_inputs(), 2U);
  s = scan("s1");
  s.intensities.assign(3, 1.0F);
  d.on_scan(s, kT0);
  EXPECT_EQ(d.rejected_inputs(), 3U);
  d.on_scan(scan(""), kT0);
  EXPECT_EQ(d.rejected_inputs(), 4U);
  EXPECT_EQ(d.core().sensors().count("s1"), 0U);
  // +-inf ranges are what sources write for no return: accepted.
  s = scan("s1");
  s.ranges[3] = std::numeric_limits<float>::infinity();
  s.ranges[4] = -std::numeric_limits<float>::infinity();
  d.on_scan(s, kT0);
  EXPECT_EQ(d.rejected_inputs(), 4U);
  ASSERT_EQ(d.core().sensors().count("s1"), 1U);
  EXPECT_EQ(d.core().sensors().at("s1").scans, 1U);
}

TEST(FusionDriver, AbsurdButFiniteMapGeometryIsRejected) {
  // A resolution of 1 km per cell or an origin a million km away is no sensor's local map;
  // the driver must survive it, and should refuse it before the core sees it.
  FusionDriver d(options(), setup(), kT0);
  OccupancyGrid far = grid("s1");
  far.origin.x = 1e9;
  d.on_local_map(far, kT0);
  OccupancyGrid coarse = grid("s2");
  coarse.resolution = 1000.0;
  d.on_local_map(coarse, kT0);
  OccupancyGrid fine = grid("s3");
  fine.resolution = 1e-9;
  d.on_local_map(fine, kT0);
  const auto out = d.tick(kT0, Time::from_seconds(kT0));  // survives
  ASSERT_TRUE(out.status.has_value());
  EXPECT_EQ(d.rejected_inputs(), 3U);
  EXPECT_EQ(d.core().sensors().size(), 0U);
}

// Issue 17: a robot map with origin 1e12 or a local map of resolution 1e-4 or 1e4 crash-looped
// the server (latched: again at every restart). Each is rejected before the core, counted per
// reason in the status, and a good map after them is still taken.
TEST(FusionDriver, EveryRejectionIsCountedPerReasonInTheStatus) {
  FusionDriver d(options(), setup(), kT0);
  OccupancyGrid robot = grid("robot");
  robot.origin.x = 1e12;
  d.on_robot_map(robot, kT0);
  OccupancyGrid fine = grid("s1");
  fine.resolution = 1e-4;
  d.on_local_map(fine, kT0);
  OccupancyGrid coarse = grid("s2");
  coarse.resolution = 1e4;
  d.on_local_map(coarse, kT0);
  OccupancyGrid huge = grid("s3");
  huge.width = huge.height = 60000;  // 3.6e9 cells claimed, 1 200 sent
  d.on_local_map(huge, kT0);
  MotionEvent m;
  m.sensor_id = "s1";
  m.point_count = 1000;  // none sent
  d.on_motion(m, kT0);
  NodeStatus peer;
  peer.node_id = "s1";
  peer.role = "sensor";
  peer.uptime_s = std::numeric_limits<double>::quiet_NaN();
  d.on_status(peer, kT0);
  const auto out = d.tick(kT0, Time::from_seconds(kT0));
  ASSERT_TRUE(out.status.has_value());
  const NodeStatus& st = *out.status;
  EXPECT_EQ(counter(st, "rejected_inputs"), 6U);
  EXPECT_EQ(counter(st, "rejected.map.origin"), 1U);
  EXPECT_EQ(counter(st, "rejected.map.resolution"), 2U);
  EXPECT_EQ(counter(st, "rejected.map.size"), 1U);
  EXPECT_EQ(counter(st, "rejected.motion.points"), 1U);
  EXPECT_EQ(counter(st, "rejected.status.uptime"), 1U);
  EXPECT_EQ(st.health, HealthLevel::kWarn);
  EXPECT_NE(st.last_error.find("status from 's1'"), std::string::npos) << st.last_error;
  EXPECT_EQ(d.core().sensors().size(), 0U);
  EXPECT_EQ(d.core().robot_map_version(), 0U);
  d.on_local_map(grid("s1"), kT0 + 1.0);
  d.on_robot_map(grid("robot"), kT0 + 1.0);
  EXPECT_EQ(d.core().sensors().size(), 1U);
  EXPECT_EQ(d.core().robot_map_version(), 1U);
  EXPECT_EQ(d.rejected_inputs(), 6U);
}

// Issue 17: a topic remapped onto sensor/local_map made a sensor "robot" that got locked
// against its own map. Data under the robot's id on the sensors' topics is refused.
TEST(FusionDriver, SensorDataNamedAsTheRobotIsRejected) {
  FusionDriver d(options(), setup(), kT0);
  d.on_local_map(grid("robot"), kT0);
  d.on_scan(scan("robot"), kT0);
  const auto out = d.tick(kT0, Time::from_seconds(kT0));
  ASSERT_TRUE(out.status.has_value());
  EXPECT_EQ(counter(*out.status, "rejected.sensor.id"), 2U);
  EXPECT_NE(out.status->last_error.find("named as the robot"), std::string::npos)
      << out.status->last_error;
  EXPECT_EQ(d.core().sensors().size(), 0U);
}

// Issue 17: a second publisher with a sensor's id at another place got the sensor relocked
// there. Data under one id from a second participant while the first is heard from is
// rejected, counted, and told in the sensor's estimate; once the first has been silent for
// server.publisher_timeout_s (a restart), the second takes the id over.
TEST(FusionDriver, ASecondPublisherUnderASensorsIdIsAContradictionUntilTheFirstFallsSilent) {
  FusionDriver d(options(), setup(), kT0);
  constexpr uint64_t kFirst = 0x1111, kSecond = 0x2222;
  d.on_local_map(grid("s1"), kT0, kFirst);
  d.on_scan(scan("s1"), kT0 + 0.1, kFirst);
  d.on_local_map(grid("s1"), kT0 + 0.5, kSecond);  // elsewhere, at once
  d.on_scan(scan("s1"), kT0 + 0.6, kSecond);
  d.on_scan(scan("s1"), kT0 + 0.7, kFirst);  // the first goes on
  EXPECT_EQ(d.core().sensors().at("s1").scans, 2U);
  EXPECT_EQ(d.core().sensors().at("s1").local_map_version, 1U);
  const auto out = d.tick(kT0 + 1.0, Time::from_seconds(kT0 + 1.0));
  ASSERT_TRUE(out.status.has_value());
  EXPECT_EQ(counter(*out.status, "rejected.sensor.two_publishers"), 2U);
  EXPECT_NE(out.status->last_error.find("two publishers"), std::string::npos)
      << out.status->last_error;
  bool told = false;
  for (const SensorPoseEstimate& e : out.estimates)
    told |=
        e.sensor_id == "s1" && e.reason.find("contradiction: two publishers") != std::string::npos;
  EXPECT_TRUE(told) << "the estimate does not say so";
  // The robot's map: the same rule, its own claim.
  d.on_robot_map(grid("robot"), kT0 + 1.0, kFirst);
  d.on_robot_map(grid("robot"), kT0 + 1.5, kSecond);
  EXPECT_EQ(d.core().robot_map_version(), 1U);
  // The first falls silent (5 s): the second takes over.
  d.on_local_map(grid("s1"), kT0 + 6.0, kSecond);
  EXPECT_EQ(d.core().sensors().at("s1").local_map_version, 2U);
  d.on_scan(scan("s1"), kT0 + 6.1, kFirst);  // now the first is the second
  EXPECT_EQ(d.core().sensors().at("s1").scans, 2U);
  // Unknown publishers (recordings) are never judged.
  d.on_scan(scan("s1"), kT0 + 6.2, 0);
  EXPECT_EQ(d.core().sensors().at("s1").scans, 3U);
  EXPECT_EQ(d.rejections().by_reason().at("robot.two_publishers"), 1U);
}

TEST(FusionDriver, StatusOfOtherRolesIsIgnored) {
  FusionDriver d(options(), setup(), kT0);
  NodeStatus st;
  st.node_id = "robot_node";
  st.role = "robot";
  d.on_status(st, kT0);
  EXPECT_TRUE(d.core().sensors().empty());
  st.node_id = "";
  st.role = "sensor";
  d.on_status(st, kT0);
  EXPECT_EQ(d.rejected_inputs(), 1U);
}

TEST(FusionDriver, StepsMapsAndStatusesFallDueAtTheirRatesInMessageTime) {
  FusionServerOptions o = options();
  o.server.step_rate_hz = 4.0;
  o.server.global_map_rate_hz = 1.0;
  o.server.status_rate_hz = 0.5;
  FusionDriver d(o, setup(), kT0);
  d.on_robot_map(grid("robot"), kT0);
  // Ticking only when due (as a run over a recording does between messages): the due
  // times are the step times, every 0.25 s.
  std::vector<double> due;
  int statuses = 0, maps = 0;
  for (double t = d.next_due(); t <= kT0 + 10.0 + 1e-9; t = d.next_due()) {
    due.push_back(t);
    const FusionOutputs out = d.tick(t, Time::from_seconds(t));
    if (out.status) {
      ++statuses;
      EXPECT_NEAR(std::fmod(t - kT0, 2.0), 0.0, 1e-9) << t;
      EXPECT_DOUBLE_EQ(out.status->uptime_s, t - kT0);
    }
    if (out.global_map) {
      ++maps;
      EXPECT_EQ(out.global_map->header.stamp, Time::from_seconds(t));
    }
  }
  ASSERT_EQ(due.size(), 41U);  // 0, 0.25, ..., 10 s
  for (std::size_t i = 0; i < due.size(); ++i)
    EXPECT_DOUBLE_EQ(due[i], kT0 + 0.25 * static_cast<double>(i));
  EXPECT_EQ(statuses, 6);  // 0, 2, ..., 10 s
  // The global map: once for the robot map; it does not change without a new robot map
  // or estimate, so later due times publish nothing.
  EXPECT_EQ(maps, 1);
  // A new robot map: published at the next global-map time, not before.
  d.on_robot_map(grid("robot"), kT0 + 10.1);
  EXPECT_FALSE(d.tick(kT0 + 10.25, Time::from_seconds(kT0 + 10.25)).global_map.has_value());
  EXPECT_FALSE(d.tick(kT0 + 10.75, Time::from_seconds(kT0 + 10.75)).global_map.has_value());
  EXPECT_TRUE(d.tick(kT0 + 11.0, Time::from_seconds(kT0 + 11.0)).global_map.has_value());
}

TEST(FusionDriver, EachNewRobotMapIsRegisteredOnAtOnceNotAtTheNextStep) {
  // Robot maps 0.1 s apart (a replay at 10x of a robot publishing once a second), each
  // 10 % larger than the last: the searching sensor is due on every one (growth), and the
  // tick after each map registers on it, although the steps are 0.5 s apart.
  FusionDriver d(options(), setup(), kT0);
  d.on_local_map(grid("s1"), kT0);
  for (int k = 0; k < 8; ++k) {
    OccupancyGrid robot = grid("robot");
    robot.width = 40U + 4U * static_cast<uint32_t>(k) * static_cast<uint32_t>(k + 1) / 2U;
    robot.data.assign(std::size_t{robot.width} * robot.height, OccupancyGrid::kFree);
    for (uint32_t x = 0; x < robot.width; ++x) robot.data[x] = OccupancyGrid::kOccupied;
    const double t = kT0 + 0.1 * (k + 1);
    d.on_robot_map(robot, t);
    d.tick(t, Time::from_seconds(t));
    EXPECT_EQ(d.core().sensors().at("s1").attempt_robot_version, d.core().robot_map_version())
        << "map " << k;
  }
  EXPECT_EQ(d.core().registrations(), 8U);
}

TEST(FusionDriver, TicksBetweenDueTimesDoNothing) {
  FusionDriver d(options(), setup(), kT0);
  EXPECT_TRUE(d.tick(kT0, Time::from_seconds(kT0)).status.has_value());
  EXPECT_EQ(d.next_due(), kT0 + 0.5);  // the next step (2 Hz)
  for (double t = kT0 + 0.1; t < kT0 + 1.0 - 1e-9; t += 0.1) {
    const FusionOutputs out = d.tick(t, Time::from_seconds(t));
    EXPECT_FALSE(out.status.has_value()) << t - kT0;
    EXPECT_FALSE(out.global_map.has_value());
  }
  EXPECT_TRUE(d.tick(kT0 + 1.0, Time::from_seconds(kT0 + 1.0)).status.has_value());
}

TEST(FusionDriver, FinishPublishesTheGlobalMapAndStatus) {
  FusionDriver d(options(), setup(), kT0);
  d.on_robot_map(grid("robot"), kT0);
  const FusionOutputs out = d.finish(kT0 + 0.3, Time::from_seconds(kT0 + 0.3));
  ASSERT_TRUE(out.global_map.has_value());
  ASSERT_TRUE(out.status.has_value());
  EXPECT_EQ(counter(*out.status, "robot_maps"), 1U);
  EXPECT_EQ(counter(*out.status, "global_maps"), 1U);
  EXPECT_EQ(d.save_error(), "");
}

// Issue 17: a damaged state used to give "state not resumed", and the next save wrote
// `sensors: []` over it.
TEST(FusionDriver, ADamagedStateIsResumedInPartNamedAndKeptAside) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("sensornet-driver-state-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::vector<fusion::FusionCore::Persisted> saved;
  for (const char* id : {"s0", "s1"}) {
    fusion::FusionCore::Persisted p;
    p.id = id;
    p.state = RegistrationState::kLocked;
    p.has_estimate = true;
    p.estimate.pose = {1.0 / 3.0, 0.25, 0.1};
    p.locked_at = 1.0;
    p.map = grid(id);
    saved.push_back(p);
  }
  fusion::save_state(dir, saved);
  std::string text;
  {
    std::ifstream in(dir / "state.yaml");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto at = text.find("pose: [", text.find("id: s1")) + 7;
  text.replace(at, text.find(',', at) - at, ".nan");
  {
    std::ofstream out(dir / "state.yaml", std::ios::trunc);
    out << text;
  }

  FusionServerOptions o = options();
  o.server.state_dir = dir;
  DriverSetup s = setup();
  s.resume = true;
  FusionDriver d(o, s, kT0);
  EXPECT_EQ(d.state_problems(), 1U);
  EXPECT_EQ(d.core().sensors().count("s0"), 1U);
  EXPECT_EQ(d.core().sensors().count("s1"), 0U);
  const FusionOutputs out = d.tick(kT0, Time::from_seconds(kT0));
  ASSERT_TRUE(out.status.has_value());
  EXPECT_EQ(counter(*out.status, "state_problems"), 1U);
  EXPECT_EQ(out.status->health, HealthLevel::kWarn);
  const std::string& error = out.status->last_error;
  EXPECT_NE(error.find((dir / "state.yaml").string() + ": sensors[1] (s1).pose: not finite"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("kept in " + (dir / "damaged-").string()), std::string::npos) << error;

  (void)d.finish(kT0 + 1.0, Time::from_seconds(kT0 + 1.0));  // saves
  EXPECT_EQ(d.save_error(), "");
  std::vector<fs::path> aside;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("damaged-", 0) == 0) aside.push_back(e.path());
  ASSERT_EQ(aside.size(), 1U);
  {
    std::ifstream in(aside[0] / "state.yaml");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()),
              text);
  }
  const fusion::LoadedState again = fusion::load_state(dir);
  EXPECT_TRUE(again.problems.empty());
  ASSERT_EQ(again.sensors.size(), 1U);
  EXPECT_EQ(again.sensors[0].id, "s0");
  EXPECT_EQ(again.sensors[0].estimate.pose, saved[0].estimate.pose);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sensornet::fusion_server

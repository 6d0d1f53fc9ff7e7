// The start-up race, forced: the robot's driver publishes its first odometry and scans before
// robot_node's participant exists, the far end of a reader that discovers its writer late
// (the race the demo lost once: a Cyclone reader that learnt of the odometry writer after
// its first sample never got it, and FastSLAM anchored its map at a later scan's pose).
// robot/odom and robot/scan keep their last samples for such a reader (kReliableHistory), so
// robot_node places the driver's very first scan, at the odometry pose of its stamp, on
// every vendor pair. No sleeps: the order is fixed by what exists when each sample is
// written. With the old volatile topics the first pose robot_node reports is a later scan's.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <tuple>

#include "sensornet/dds/participant.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
using Pair = std::tuple<dds::Vendor, dds::Vendor>;  // robot_node's, the driver's
const std::string kIntel = SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz";

// The first few scans go out before robot_node starts; all of it fits the topics' history
// (200 per instance: 3 s of 50 Hz odometry is 150 samples), so nothing is overwritten.
constexpr int kScansBeforeRobotNode = 3;
constexpr double kDriveS = 3.0;

class RobotNodeLate : public ::testing::TestWithParam<Pair> {};

TEST_P(RobotNodeLate, PlacesTheFirstScanItWasNeverOnlineFor) {
  const auto [robot_vendor, driver_vendor] = GetParam();
  testing::DomainLease domain;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sensornet-robot-late-" + std::to_string(domain.id()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "robot.yaml") << "log_level: warn\nslam: {particles: 10}\n"
                                    << "backend: {enabled: false}\n"
                                    << "dds: {vendor: " << dds::to_string(robot_vendor)
                                    << ", domain: " << domain.id() << ", loopback: true}\n";

  auto path = robot_sim::load_carmen_trajectory(kIntel);
  path.resize(40);
  robot_sim::SimRobotOptions o;
  o.world = worlds::world_from_carmen(kIntel);
  for (const auto& p : path) o.waypoints.push_back({p.pose.x, p.pose.y});
  o.scan_every = 4;
  o.start_time = Time::now();
  robot_sim::SimulatedRobot robot(o);

  dds::Participant driver(testing::loopback_options(driver_vendor, domain.id(), "driver"));
  auto odom_writer = driver.create_writer(topics::kRobotOdometry);
  auto scan_writer = driver.create_writer(topics::kRobotScan);
  dds::Participant observer(testing::loopback_options(driver_vendor, domain.id(), "observer"));
  auto trajectories = observer.create_reader(topics::kRobotTrajectory);
  auto statuses = observer.create_reader(topics::kStatus, {.queue_capacity = 100});

  std::map<int64_t, Pose2D> odometry_at;  // every odometry sample written, by stamp
  std::optional<Time> first_scan;
  int scans = 0;
  auto drive_until = [&](auto done) {
    while (!done()) {
      auto step = robot.next();
      ASSERT_TRUE(step.has_value()) << "the path ended early";
      if (step->kind == robot_sim::StepKind::kOdometry) {
        odometry_at[step->stamp.nanoseconds()] = step->odom.pose.pose;
        odom_writer.write(step->odom);
      } else {
        if (!first_scan) first_scan = step->stamp;
        ++scans;
        scan_writer.write(step->scan);
      }
    }
  };
  // Before robot_node exists: its readers cannot have discovered anything yet.
  drive_until([&] { return scans == kScansBeforeRobotNode; });
  ASSERT_EQ(odom_writer.matched_readers(), 0);

  testing::ChildProcess node({SENSORNET_ROBOT_NODE, "--config", (dir / "robot.yaml").string()});
  ASSERT_TRUE(odom_writer.wait_for_matched(1, 60s));
  ASSERT_TRUE(scan_writer.wait_for_matched(1, 60s));
  const int64_t end_ns = first_scan->nanoseconds() + static_cast<int64_t>(kDriveS * 1e9);
  drive_until([&] { return odometry_at.rbegin()->first >= end_ns; });
  // Every sample reached robot_node's readers (a reader that has not discovered the writer
  // yet has acknowledged nothing), then robot_node stops and publishes its final path.
  ASSERT_TRUE(odom_writer.wait_for_acks(60s));
  ASSERT_TRUE(scan_writer.wait_for_acks(60s));
  // And robot_node has taken every scan in (placed, or waiting for odometry past its end):
  // a loaded machine may still hold some in its queues (a CI run saw 21 of 30 placed).
  const auto busy_until = std::chrono::steady_clock::now() + 60s;
  for (uint64_t taken = 0;
       taken < static_cast<uint64_t>(scans) && std::chrono::steady_clock::now() < busy_until;) {
    statuses.wait(100ms);
    for (const auto& st : statuses.take()) {
      if (st.data.role != "robot") continue;
      std::map<std::string, uint64_t> c;
      for (const auto& kv : st.data.counters) c[kv.name] = kv.value;
      taken = std::max(taken, c["scans"] + c["scans_dropped"] + c["scans_pending"]);
    }
  }
  node.terminate();
  EXPECT_EQ(node.wait(), 0);

  std::optional<Trajectory> last;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < deadline &&
         !(last && last->poses.size() + 2 >= static_cast<std::size_t>(scans))) {
    trajectories.wait(100ms);
    observer.spin_once(0ms);
    for (auto& t : trajectories.take()) last = std::move(t.data);
  }
  ASSERT_TRUE(last.has_value()) << "robot_node published no path";
  ASSERT_FALSE(last->poses.empty());
  // Every scan placed (the last one or two may wait for odometry past their end).
  EXPECT_GE(last->poses.size() + 2, static_cast<std::size_t>(scans));
  const TimedPose2D& first = last->poses.front();
  EXPECT_EQ(first.stamp.nanoseconds(), first_scan->nanoseconds())
      << "robot_node's path starts "
      << static_cast<double>(first.stamp.nanoseconds() - first_scan->nanoseconds()) * 1e-6
      << " ms after the driver's first scan: it missed the samples sent before it started";
  // FastSLAM starts every particle at the first scan's odometry pose; odometry and scans share
  // stamps here (50 Hz and 10 Hz), so that pose is the odometry sample of the same stamp.
  const auto odom = odometry_at.find(first_scan->nanoseconds());
  ASSERT_NE(odom, odometry_at.end());
  EXPECT_NEAR(first.pose.x, odom->second.x, 1e-3);
  EXPECT_NEAR(first.pose.y, odom->second.y, 1e-3);
  EXPECT_NEAR(std::remainder(first.pose.theta - odom->second.theta, 2 * M_PI), 0.0, 1e-3);
  std::filesystem::remove_all(dir);
}

std::string pair_name(const ::testing::TestParamInfo<Pair>& p) {
  return std::string("robot_node_") + std::string(dds::to_string(std::get<0>(p.param))) +
         "_driver_" + std::string(dds::to_string(std::get<1>(p.param)));
}

INSTANTIATE_TEST_SUITE_P(
    VendorPairs, RobotNodeLate,
    ::testing::Combine(::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds),
                       ::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds)),
    pair_name);

}  // namespace
}  // namespace sensornet

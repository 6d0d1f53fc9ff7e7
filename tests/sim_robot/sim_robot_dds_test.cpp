// A running sensornet-sim-robot process, seen from a subscriber on the other vendor: it
// waits for the scan reader, then its odometry, scans and status arrive with its ids
// and increasing stamps, and it exits 0 at the end of the path.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "vendor_param.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;

class SimRobotDds : public ::testing::TestWithParam<dds::Vendor> {};

std::filesystem::path write_config(const std::string& vendor, uint32_t domain) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sensornet-sim-robot-" + vendor + "-" + std::to_string(domain));
  std::filesystem::create_directories(dir);
  const auto path = dir / "sim-robot.yaml";
  // 1 m at 1 m/s, paced at 2x: 0.5 s of messages, 51 odometry and 41 scans (UTM-30LX).
  std::ofstream(path) << "robot_id: r9\n"
                         "world: {carmen: " SENSORNET_DATA_DIR
                         "/carmen/intel-corrected.log.gz}\n"
                         "path: {waypoints: [[0.6, 0.0], [1.6, 0.0]], speed: 1.0}\n"
                         "lidar: {sensor_id: r9-lidar}\n"
                         "realtime: true\n"
                         "realtime_factor: 2.0\n"
                         "wait_for_reader: 30.0\n"
                         "dds: {vendor: "
                      << vendor << ", domain: " << domain << ", loopback: true}\n";
  return path;
}

TEST_P(SimRobotDds, SubscriberReceivesOdometryScansAndStatus) {
  testing::DomainLease domain;
  const std::string vendor(dds::to_string(GetParam()));
  dds::ParticipantOptions po = testing::loopback_options(dds::other(GetParam()), domain.id());
  dds::Participant participant(po);
  auto odometry = participant.create_reader(topics::kRobotOdometry);
  auto scans = participant.create_reader(topics::kRobotScan);
  auto status = participant.create_reader(topics::kStatus);

  testing::ChildProcess node({SENSORNET_SIM_ROBOT, "--config",
                              write_config(vendor, domain.id()).string(), "--log-level", "warn"});
  std::vector<Odometry> odom;
  std::vector<LaserScan> scan;
  std::optional<NodeStatus> last_status;
  const auto drain = [&] {
    for (auto& s : odometry.take()) odom.push_back(std::move(s.data));
    for (auto& s : scans.take()) scan.push_back(std::move(s.data));
    for (auto& s : status.take()) last_status = std::move(s.data);
  };
  // Take samples while it runs (the scan reader keeps only what its queue holds).
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline && odom.size() < 51) {
    scans.wait(50ms);
    drain();
  }
  EXPECT_EQ(node.wait(), 0);
  drain();
  for (int i = 0; i < 20 && !last_status; ++i) {
    status.wait(100ms);
    drain();
  }

  std::printf("received %zu odometry, %zu scans\n", odom.size(), scan.size());
  EXPECT_GE(odom.size(), 40U) << "reliable; the first few may go before the reader matched";
  EXPECT_GE(scan.size(), 10U) << "best effort, but most of the 41 arrive on loopback";
  for (std::size_t i = 0; i < odom.size(); ++i) {
    EXPECT_EQ(odom[i].robot_id, "r9");
    if (i > 0) {
      EXPECT_GT(odom[i].header.stamp, odom[i - 1].header.stamp) << i;
    }
  }
  for (std::size_t i = 0; i < scan.size(); ++i) {
    EXPECT_EQ(scan[i].sensor_id, "r9-lidar");
    EXPECT_EQ(scan[i].ranges.size(), 1081U);
    EXPECT_FLOAT_EQ(scan[i].scan_time, 0.025F);
    if (i > 0) {
      EXPECT_GT(scan[i].header.stamp, scan[i - 1].header.stamp) << i;
    }
  }
  if (!odom.empty()) {
    // stamps: wall (the default): the path starts about now.
    const double now =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    EXPECT_NEAR(odom.back().header.stamp.seconds(), now, 60.0);
    // It drove from (0.6, 0) towards (1.6, 0): the odometry ends near there.
    EXPECT_NEAR(odom.back().pose.pose.x, 1.6, 0.2);
  }
  ASSERT_TRUE(last_status.has_value());
  EXPECT_EQ(last_status->node_id, "r9");
  EXPECT_EQ(last_status->role, "robot-sim");
  EXPECT_EQ(last_status->vendor, vendor);
}

INSTANTIATE_TEST_SUITE_P(Vendors, SimRobotDds, testing::all_vendors(), testing::vendor_name);

}  // namespace
}  // namespace sensornet

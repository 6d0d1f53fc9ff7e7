// A running sensor_node process, seen from a subscriber: its scans, its local map
// (checked against the world's ground truth) and its status arrive, on each vendor.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>

#include "map_agreement.hpp"
#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "sensornet/worlds/carmen_world.hpp"
#include "vendor_param.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;

class SensorNodeDds : public ::testing::TestWithParam<dds::Vendor> {};

std::filesystem::path write_config(const std::string& vendor, uint32_t domain, int max_scans = 50) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sensornet-sensor-node-" + vendor + "-" + std::to_string(domain));
  std::filesystem::create_directories(dir);
  const auto path = dir / "sensor.yaml";
  std::ofstream(path) << "node_id: s7\n"
                         "dds: {vendor: "
                      << vendor << ", domain: " << domain
                      << ", loopback: true}\n"
                         "source:\n"
                         "  type: sim\n"
                         "  sim:\n"
                         "    world: {carmen: " SENSORNET_DATA_DIR
                         "/carmen/intel-corrected.log.gz}\n"
                         "    pose: [0.6, 0.0, 0.0]\n"
                         "    realtime: true\n"
                         "    max_scans: "
                      << max_scans
                      << "\n"
                         "publish: {map_rate_hz: 5.0}\n";
  return path;
}

TEST_P(SensorNodeDds, SubscriberReceivesScansTheLocalMapAndStatus) {
  testing::DomainLease domain;
  const std::string vendor(dds::to_string(GetParam()));
  // The subscriber runs on the other vendor: the node must interoperate too.
  dds::ParticipantOptions po = testing::loopback_options(dds::other(GetParam()), domain.id());
  dds::Participant participant(po);
  auto scans = participant.create_reader(topics::kSensorScan);
  auto maps = participant.create_reader(topics::kSensorMap);
  auto status = participant.create_reader(topics::kStatus);

  testing::ChildProcess node({SENSORNET_SENSOR_NODE, "--config",
                              write_config(vendor, domain.id()).string(), "--log-level", "warn"});
  std::size_t scan_count = 0;
  std::optional<OccupancyGrid> last_map;
  std::optional<NodeStatus> last_status;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  // The node publishes its final map when its 50 scans are done; wait for the
  // node's map after the last scan by waiting for its exit first.
  const int code = node.wait();
  EXPECT_EQ(code, 0);
  while (std::chrono::steady_clock::now() < deadline &&
         (!last_map || !last_status || scan_count == 0)) {
    participant.spin_once(50ms);
    for (auto& s : scans.take()) {
      EXPECT_EQ(s.data.sensor_id, "s7");
      EXPECT_EQ(s.data.ranges.size(), 683U);
      ++scan_count;
    }
    for (auto& m : maps.take()) last_map = std::move(m.data);
    for (auto& s : status.take()) last_status = std::move(s.data);
    if (!last_map || !last_status) maps.wait(100ms);
  }
  EXPECT_GE(scan_count, 10U) << "best effort, but most of the 50 scans arrive on loopback";
  ASSERT_TRUE(last_map.has_value());
  EXPECT_EQ(last_map->map_id, "s7");
  EXPECT_EQ(last_map->width, 240U);  // 12 m at 50 mm
  const OccupancyGrid world =
      worlds::map_carmen_log(SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz");
  const auto agreement = testing::map_agreement(*last_map, {0.6, 0.0, 0.0}, world);
  EXPECT_GT(agreement.compared, 2000U);
  EXPECT_GE(agreement.fraction(), 0.95);
  EXPECT_GE(agreement.occupied_fraction(), 0.9);
  ASSERT_TRUE(last_status.has_value());
  EXPECT_EQ(last_status->node_id, "s7");
  EXPECT_EQ(last_status->role, "sensor");
  EXPECT_EQ(last_status->vendor, vendor);
  std::map<std::string, uint64_t> counters;
  for (const auto& c : last_status->counters) counters[c.name] = c.value;
  EXPECT_EQ(counters["scans"], 50U);
}

TEST_P(SensorNodeDds, StopsCleanlyOnSigtermAndPublishesItsLastMap) {
  testing::DomainLease domain;
  const std::string vendor(dds::to_string(GetParam()));
  dds::ParticipantOptions po = testing::loopback_options(GetParam(), domain.id());
  dds::Participant participant(po);
  auto scans = participant.create_reader(topics::kSensorScan);
  auto maps = participant.create_reader(topics::kSensorMap);
  testing::ChildProcess node({SENSORNET_SENSOR_NODE, "--config",
                              write_config(vendor, domain.id(), 0).string(), "--log-level",
                              "warn"});
  ASSERT_TRUE(scans.wait(60s)) << "the node never published a scan";
  node.terminate();
  EXPECT_EQ(node.wait(), 0);
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  std::optional<OccupancyGrid> map;
  while (!map && std::chrono::steady_clock::now() < deadline) {
    maps.wait(100ms);
    for (auto& m : maps.take()) map = std::move(m.data);
  }
  ASSERT_TRUE(map.has_value());
  EXPECT_EQ(map->map_id, "s7");
}

INSTANTIATE_TEST_SUITE_P(Vendors, SensorNodeDds, testing::all_vendors(), testing::vendor_name);

}  // namespace
}  // namespace sensornet

// dds.discovery_server: Fast DDS participants that are clients of a Discovery Server
// (fastdds-tools' fast-discovery-server, what `fastdds discovery` runs) find each other through it
// and exchange samples; Cyclone DDS, which has no such protocol, refuses the setting by name.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;

dds::ParticipantOptions client(dds::Vendor vendor, uint32_t domain, const std::string& server) {
  dds::ParticipantOptions o = testing::loopback_options(vendor, domain, "ds-client");
  o.transport.discovery_server = server;
  o.transport.shared_memory = false;
  return o;
}

TEST(DiscoveryServer, FastDdsClientsFindEachOtherThroughTheServer) {
  if (::access(SENSORNET_FASTDDS_TOOL, X_OK) != 0)
    GTEST_SKIP() << "no fast-discovery-server (fastdds-tools)";
  testing::DomainLease domain;
  // A port of the lease's own: parallel tests never share a server.
  const std::string port = std::to_string(21000 + domain.id());
  testing::ChildProcess server({SENSORNET_FASTDDS_TOOL, "-i", "0", "-l", "127.0.0.1", "-p", port});
  const std::string address = "127.0.0.1:" + port;
  dds::Participant a(client(dds::Vendor::kFastDds, domain.id(), address));
  dds::Participant b(client(dds::Vendor::kFastDds, domain.id(), address));
  auto writer = a.create_writer(topics::kSensorPose);
  auto reader = b.create_reader(topics::kSensorPose);
  ASSERT_TRUE(writer.wait_for_matched(1, 60s)) << "the clients never met through the server";
  SensorPoseEstimate e;
  e.sensor_id = "through-the-server";
  e.fit_score = 0.75;
  writer.write(e);  // latched: reaches the reader whichever side matched first
  std::vector<dds::Sample<SensorPoseEstimate>> got;
  for (int i = 0; i < 600 && got.empty(); ++i) {
    reader.wait(100ms);
    got = reader.take();
  }
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].data.sensor_id, "through-the-server");
  EXPECT_EQ(got[0].data.fit_score, 0.75);
  server.terminate();
  server.wait();
}

TEST(DiscoveryServer, CycloneRefusesItByName) {
  testing::DomainLease domain;
  try {
    dds::Participant p(client(dds::Vendor::kCycloneDds, domain.id(), "127.0.0.1:11811"));
    FAIL() << "a Cyclone participant accepted a Discovery Server";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("Discovery Server"), std::string::npos) << e.what();
  }
}

TEST(DiscoveryServer, AnAddressWithoutAPortIsRefused) {
  testing::DomainLease domain;
  EXPECT_THROW(dds::Participant(client(dds::Vendor::kFastDds, domain.id(), "127.0.0.1")),
               dds::DdsError);
  EXPECT_THROW(dds::Participant(client(dds::Vendor::kFastDds, domain.id(), "127.0.0.1:12ab")),
               dds::DdsError);
}

}  // namespace
}  // namespace sensornet

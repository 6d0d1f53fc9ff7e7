// Fast DDS <-> Cyclone DDS across two processes, in both directions: every topic
// type, two keys each, every field compared exactly.

#include <gtest/gtest.h>

#include <string>

#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/exchange.hpp"
#include "sensornet/testing/test_domain.hpp"

namespace sensornet {
namespace {

std::vector<std::string> peer(const char* role, dds::Vendor vendor, uint32_t domain) {
  return {SENSORNET_DDS_PEER,
          "--role",
          role,
          "--vendor",
          std::string(dds::to_string(vendor)),
          "--domain",
          std::to_string(domain)};
}

// The peer process writes on `peer_vendor`; this process reads on the other vendor.
void peer_writes(dds::Vendor peer_vendor) {
  testing::DomainLease domain;
  testing::ChildProcess child(peer("write", peer_vendor, domain.id()));
  dds::ParticipantOptions o =
      testing::loopback_options(dds::other(peer_vendor), domain.id(), "interop_reader");
  dds::Participant participant(o);
  EXPECT_EQ(testing::run_reader(participant, {}, child.stdin_fd()), "ok");
  EXPECT_EQ(child.wait(), 0);
}

// This process writes on the other vendor; the peer process reads on `peer_vendor`.
void peer_reads(dds::Vendor peer_vendor) {
  testing::DomainLease domain;
  testing::ChildProcess child(peer("read", peer_vendor, domain.id()));
  dds::ParticipantOptions o =
      testing::loopback_options(dds::other(peer_vendor), domain.id(), "interop_writer");
  dds::Participant participant(o);
  // The peer's report line on its stdout is also the writer's signal to stop.
  std::string report;
  EXPECT_EQ(testing::run_writer(participant, {}, child.stdout_fd(), &report), "");
  EXPECT_EQ(report, "ok") << "what the reader process received";
  EXPECT_EQ(child.wait(), 0);
}

TEST(Interop, FastDdsWriterToCycloneReader) { peer_writes(dds::Vendor::kFastDds); }
TEST(Interop, CycloneWriterToFastDdsReader) { peer_writes(dds::Vendor::kCycloneDds); }
TEST(Interop, CycloneReaderProcessGetsFastDdsSamples) { peer_reads(dds::Vendor::kCycloneDds); }
TEST(Interop, FastDdsReaderProcessGetsCycloneSamples) { peer_reads(dds::Vendor::kFastDds); }

}  // namespace
}  // namespace sensornet

// The smoke demo's two nodes, as `make demo` runs them: publisher on one vendor,
// subscriber on the other, both must exit 0 (the subscriber only does once it has
// the map and 20 of the 30 best-effort scans).

#include <gtest/gtest.h>

#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "vendor_param.hpp"

namespace sensornet {
namespace {

class DemoSmoke : public ::testing::TestWithParam<dds::Vendor> {};

TEST_P(DemoSmoke, SubscriberOnTheOtherVendorReceivesScansAndTheMap) {
  testing::DomainLease domain;
  const std::string d = std::to_string(domain.id());
  testing::ChildProcess sub({SENSORNET_DEMO_SUBSCRIBER, "--dds",
                             std::string(dds::to_string(dds::other(GetParam()))), "--domain", d,
                             "--loopback", "--scans", "20", "--log-level", "warn"});
  testing::ChildProcess pub({SENSORNET_DEMO_PUBLISHER, "--dds",
                             std::string(dds::to_string(GetParam())), "--domain", d, "--loopback",
                             "--scans", "30", "--log-level", "warn"});
  EXPECT_EQ(sub.wait(), 0);
  EXPECT_EQ(pub.wait(), 0);
}

INSTANTIATE_TEST_SUITE_P(Vendors, DemoSmoke, testing::all_vendors(), testing::vendor_name);

}  // namespace
}  // namespace sensornet

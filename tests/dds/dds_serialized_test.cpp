// Serialized samples (Participant::create_serialized_writer/reader): bytes of a type the DDS
// layer knows by name alone cross both vendors, in both directions, exactly as written, small
// and fragmented; a reader of another type name on the same topic never matches.

#include <gtest/gtest.h>

#include <chrono>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "vendor_param.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;

constexpr std::string_view kType = "sensornet_test::msg::dds_::Blob_";
constexpr dds::QosSettings kLatched{.reliable = true, .transient_local = true, .depth = 1};

// CDR little-endian: the header, then `n` bytes of a pattern no two offsets share nearby.
std::vector<uint8_t> blob(std::size_t n, uint8_t seed) {
  std::vector<uint8_t> b = {0x00, 0x01, 0x00, 0x00};
  for (std::size_t i = 0; i < n; ++i) b.push_back(static_cast<uint8_t>(seed + i * 7 + (i >> 8)));
  return b;
}

class Serialized : public ::testing::TestWithParam<dds::Vendor> {};

TEST_P(Serialized, BytesCrossBothVendorsAsTheyWereWrittenSmallAndFragmented) {
  const testing::DomainLease domain;
  const dds::Vendor vendor = GetParam();
  dds::Participant writer_side(testing::loopback_options(vendor, domain.id(), "writer"));
  dds::Participant same(testing::loopback_options(vendor, domain.id(), "same"));
  dds::Participant other(testing::loopback_options(dds::other(vendor), domain.id(), "other"));
  // 37: not a multiple of 4 (the protocol pads); 1 MB: fragmented on both vendors.
  const std::vector<std::vector<uint8_t>> sent = {blob(33, 1), blob((1u << 20) + 3, 9)};
  for (const auto& bytes : sent) {
    const std::string topic = "rt/serialized_" + std::to_string(bytes.size());
    auto writer = writer_side.create_serialized_writer(kType, topic, kLatched);
    auto r_same = same.create_serialized_reader(kType, topic, kLatched);
    auto r_other = other.create_serialized_reader(kType, topic, kLatched);
    std::optional<std::vector<uint8_t>> got_same, got_other;
    r_same.on_sample([&](const dds::Sample<dds::SerializedSample>& s) { got_same = s.data.bytes; });
    r_other.on_sample(
        [&](const dds::Sample<dds::SerializedSample>& s) { got_other = s.data.bytes; });
    writer.write(dds::SerializedSample{bytes});  // latched: the readers get it once matched
    const auto deadline = std::chrono::steady_clock::now() + 60s;  // a give-up bound
    while ((!got_same || !got_other) && std::chrono::steady_clock::now() < deadline) {
      same.spin_once(20ms);
      other.spin_once(20ms);
    }
    ASSERT_TRUE(got_same) << topic << ": nothing on " << dds::to_string(vendor);
    ASSERT_TRUE(got_other) << topic << ": nothing on " << dds::to_string(dds::other(vendor));
    EXPECT_TRUE(*got_same == bytes)
        << topic << ": " << got_same->size() << " bytes of " << bytes.size();
    EXPECT_TRUE(*got_other == bytes)
        << topic << ": " << got_other->size() << " bytes of " << bytes.size();
  }
}

TEST_P(Serialized, AReaderOfAnotherTypeNameOnTheTopicNeverMatches) {
  const testing::DomainLease domain;
  const dds::Vendor vendor = GetParam();
  dds::Participant writer_side(testing::loopback_options(vendor, domain.id(), "writer"));
  dds::Participant right(testing::loopback_options(dds::other(vendor), domain.id(), "right"));
  dds::Participant wrong(testing::loopback_options(dds::other(vendor), domain.id(), "wrong"));
  const std::string topic = "rt/typed";
  auto writer = writer_side.create_serialized_writer(kType, topic, kLatched);
  auto r_wrong =
      wrong.create_serialized_reader("sensornet_test::msg::dds_::Other_", topic, kLatched);
  auto r_right = right.create_serialized_reader(kType, topic, kLatched);
  int wrong_samples = 0;
  bool got = false;
  r_wrong.on_sample([&](const dds::Sample<dds::SerializedSample>&) { ++wrong_samples; });
  r_right.on_sample([&](const dds::Sample<dds::SerializedSample>&) { got = true; });
  writer.write(dds::SerializedSample{blob(12, 3)});
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!got && std::chrono::steady_clock::now() < deadline) {
    right.spin_once(20ms);
    wrong.spin_once(20ms);
  }
  ASSERT_TRUE(got);
  // The wrong reader was discovered with the right one: a match would have been made by now.
  wrong.spin_once(0ms);
  EXPECT_EQ(wrong_samples, 0);
  EXPECT_EQ(r_wrong.matched_writers(), 0);
  EXPECT_EQ(writer.matched_readers(), 1);
}

INSTANTIATE_TEST_SUITE_P(Vendors, Serialized, testing::all_vendors(), testing::vendor_name);

}  // namespace
}  // namespace sensornet

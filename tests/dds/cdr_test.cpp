// Our CDR codec against the vendors' own serializers: the bytes a recording stores must be
// the bytes Fast DDS and Cyclone DDS put on the wire, and decode back to the same sample.

#include "sensornet/messages/cdr.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cstring>
#include <string>

#include "sensornet/testing/fixtures.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "vendor_bytes.hpp"

namespace sensornet {
namespace {

template <class T>
T fixture() {
  return testing::make_fixture<T>("unit-7", {.grid_width = 37, .grid_height = 23});
}

template <class T>
class CdrCodec : public ::testing::Test {};
using Types = ::testing::Types<LaserScan, OccupancyGrid, Odometry, RobotPose, Trajectory,
                               SensorPoseEstimate, NodeStatus, MotionEvent, RobotGraph>;
TYPED_TEST_SUITE(CdrCodec, Types);

TYPED_TEST(CdrCodec, EncodesTheBytesFastDdsSerializes) {
  const auto sample = fixture<TypeParam>();
  const auto ours = cdr::encode(sample);
  EXPECT_EQ(ours, testing::fastdds_bytes(sample));
  EXPECT_EQ(cdr::decode<TypeParam>(ours), sample);
}

TYPED_TEST(CdrCodec, MatchesCycloneUpToItsPadding) {
  const testing::DomainLease domain;
  const auto sample = fixture<TypeParam>();
  const auto ours = cdr::encode(sample);
  auto theirs = testing::cyclone_bytes(sample, domain.id());
  ASSERT_GE(theirs.size(), ours.size());
  // Cyclone pads to 4 bytes and says how many in the low bits of the options.
  EXPECT_LE(theirs.size() - ours.size(), 3U);
  EXPECT_EQ(theirs[0], 0x00);
  EXPECT_EQ(theirs[1], 0x01);
  EXPECT_EQ(std::vector<uint8_t>(theirs.data() + 4, theirs.data() + ours.size()),
            std::vector<uint8_t>(ours.data() + 4, ours.data() + ours.size()));
  EXPECT_EQ(cdr::decode<TypeParam>(theirs), sample);
}

TYPED_TEST(CdrCodec, EveryTruncationIsANamedErrorNeverACrash) {
  const auto bytes = cdr::encode(fixture<TypeParam>());
  // The last 3 bytes may be padding only when nothing after them is data; cut everywhere.
  for (std::size_t n = 0; n + 1 < bytes.size(); ++n) {
    const std::span<const uint8_t> cut(bytes.data(), n);
    try {
      (void)cdr::decode<TypeParam>(cut);
      // Only a cut inside trailing zero padding of a string/sequence end can still parse.
      ADD_FAILURE() << "a " << n << "-byte prefix of " << bytes.size() << " decoded";
    } catch (const cdr::DecodeError& e) {
      EXPECT_NE(std::string(e.what()).find(" at byte "), std::string::npos) << e.what();
    }
  }
}

TEST(CdrCodecErrors, NameTheFieldAndTheOffset) {
  auto bytes = cdr::encode(fixture<LaserScan>());
  // header.stamp (8) + frame_id length at byte 12: make it claim 1 GB.
  const uint32_t huge = 1U << 30;
  std::memcpy(bytes.data() + 12, &huge, 4);
  try {
    (void)cdr::decode<LaserScan>(bytes);
    FAIL() << "decoded a 1 GB frame_id";
  } catch (const cdr::DecodeError& e) {
    EXPECT_STREQ(e.what(), ("LaserScan.header.frame_id at byte 16: string of 1073741824 bytes "
                            "runs past the end of the " +
                            std::to_string(bytes.size()) + "-byte payload")
                               .c_str());
  }
}

TEST(CdrCodecErrors, RejectsAForeignEncapsulationAndBadEnums) {
  auto bytes = cdr::encode(fixture<SensorPoseEstimate>());
  auto xcdr2 = bytes;
  xcdr2[1] = 0x07;  // D_CDR2_LE
  EXPECT_THROW((void)cdr::decode<SensorPoseEstimate>(xcdr2), cdr::DecodeError);
  // state's 4 bytes: where the encodings of two states differ.
  SensorPoseEstimate other = fixture<SensorPoseEstimate>();
  other.state = other.state == RegistrationState::kLocked ? RegistrationState::kSearching
                                                          : RegistrationState::kLocked;
  const auto other_bytes = cdr::encode(other);
  ASSERT_EQ(other_bytes.size(), bytes.size());
  const auto at = static_cast<std::size_t>(
      std::mismatch(bytes.begin(), bytes.end(), other_bytes.begin()).first - bytes.begin());
  ASSERT_LT(at + 4, bytes.size());
  const int32_t bad = 9;
  std::memcpy(bytes.data() + (at / 4) * 4, &bad, 4);
  try {
    (void)cdr::decode<SensorPoseEstimate>(bytes);
    FAIL();
  } catch (const cdr::DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("SensorPoseEstimate.state"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("enum value 9"), std::string::npos);
  }
  auto extra = cdr::encode(fixture<Odometry>());
  extra.resize(extra.size() + 8, 0);
  EXPECT_THROW((void)cdr::decode<Odometry>(extra), cdr::DecodeError);
}

TEST(CdrCodecErrors, RejectsABooleanThatIsNeitherZeroNorOne) {
  RobotGraph g;
  g.robot_id = "r";
  g.nodes.resize(1);
  const auto off = cdr::encode(g);
  g.nodes[0].fixed = true;
  auto on = cdr::encode(g);
  ASSERT_EQ(on.size(), off.size());
  const auto at =
      static_cast<std::size_t>(std::mismatch(on.begin(), on.end(), off.begin()).first - on.begin());
  ASSERT_LT(at, on.size());
  EXPECT_EQ(on[at], 1);
  EXPECT_TRUE(cdr::decode<RobotGraph>(on).nodes[0].fixed);
  on[at] = 2;
  try {
    (void)cdr::decode<RobotGraph>(on);
    FAIL() << "decoded a boolean byte of 2";
  } catch (const cdr::DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("RobotGraph.nodes[].fixed"), std::string::npos)
        << e.what();
  }
}

TEST(CdrCodecErrors, DecodesBigEndianPayloads) {
  // A hand-made CDR_BE Time-led header: OccupancyGrid with an empty grid.
  OccupancyGrid g;
  g.header.stamp = {1, 2};
  g.map_id = "m";
  g.resolution = 0.05;
  g.width = 0;
  const auto le = cdr::encode(g);
  std::vector<uint8_t> be = {0x00, 0x00, 0x00, 0x00};
  auto put = [&be](const void* p, std::size_t n) {
    while ((be.size() - 4) % n) be.push_back(0);
    const auto* b = static_cast<const uint8_t*>(p);
    for (std::size_t i = 0; i < n; ++i) be.push_back(b[n - 1 - i]);
  };
  const int32_t sec = 1;
  const uint32_t ns = 2, one = 1, two = 2, zero = 0;
  put(&sec, 4);
  put(&ns, 4);
  put(&one, 4);  // frame_id: "" with its NUL
  be.push_back(0);
  put(&two, 4);  // map_id "m"
  be.push_back('m');
  be.push_back(0);
  put(&g.resolution, 8);
  put(&zero, 4);
  put(&zero, 4);
  for (int i = 0; i < 3; ++i) put(&g.origin.x, 8);
  put(&zero, 4);
  EXPECT_EQ(be.size(), le.size());
  EXPECT_EQ(cdr::decode<OccupancyGrid>(be), g);
}

}  // namespace
}  // namespace sensornet

// The vendor-neutral parts of the DDS layer: vendor selection, QoS presets, the
// topic table, and the dispatcher's threading contract.

#include <gtest/gtest.h>

#include <set>

#include <stdlib.h>
#include <map>

#include <condition_variable>
#include <mutex>
#include <thread>

#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "vendor_param.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;

TEST(Vendor, ParsesBothNamesAndRejectsOthers) {
  EXPECT_EQ(dds::parse_vendor("fastdds"), dds::Vendor::kFastDds);
  EXPECT_EQ(dds::parse_vendor("cyclonedds"), dds::Vendor::kCycloneDds);
  EXPECT_EQ(dds::parse_vendor(dds::to_string(dds::Vendor::kCycloneDds)), dds::Vendor::kCycloneDds);
  try {
    dds::parse_vendor("opendds");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("opendds"), std::string::npos);
  }
}

TEST(Vendor, EnvironmentSelectsAndNamesTheVariableOnError) {
  ::setenv("SENSORNET_DDS", "cyclonedds", 1);
  EXPECT_EQ(dds::vendor_from_environment(), dds::Vendor::kCycloneDds);
  ::setenv("SENSORNET_DDS", "", 1);
  EXPECT_EQ(dds::vendor_from_environment(dds::Vendor::kCycloneDds), dds::Vendor::kCycloneDds);
  ::setenv("SENSORNET_DDS", "zenoh", 1);
  try {
    dds::vendor_from_environment();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SENSORNET_DDS"), std::string::npos);
  }
  ::unsetenv("SENSORNET_DDS");
}

TEST(Qos, PresetsMatchTheReadmeTable) {
  using dds::QosProfile;
  EXPECT_EQ(dds::qos_settings(QosProfile::kSensorData),
            (dds::QosSettings{.reliable = false, .transient_local = false, .depth = 5}));
  EXPECT_EQ(dds::qos_settings(QosProfile::kLatchedState),
            (dds::QosSettings{.reliable = true, .transient_local = true, .depth = 1}));
  EXPECT_EQ(dds::qos_settings(QosProfile::kReliableStream),
            (dds::QosSettings{.reliable = true, .transient_local = false, .depth = 100}));
  EXPECT_EQ(dds::qos_settings(QosProfile::kReliableHistory),
            (dds::QosSettings{.reliable = true, .transient_local = true, .depth = 200}));
  EXPECT_EQ(dds::qos_settings(QosProfile::kStatus),
            (dds::QosSettings{
                .reliable = true, .transient_local = true, .depth = 1, .liveliness_lease_s = 3.0}));
}

TEST(Topics, ScansAreBestEffortAndMapsLatched) {
  EXPECT_FALSE(dds::qos_settings(topics::kSensorScan.qos).reliable);
  EXPECT_TRUE(dds::qos_settings(topics::kSensorMap.qos).transient_local);
  EXPECT_TRUE(dds::qos_settings(topics::kGlobalMap.qos).transient_local);
  EXPECT_TRUE(dds::qos_settings(topics::kSensorPose.qos).transient_local);
  EXPECT_GT(dds::qos_settings(topics::kStatus.qos).liveliness_lease_s, 0.0);
  // What SLAM runs on reaches a robot_node that discovers its driver late (RobotNodeLate).
  EXPECT_EQ(topics::kRobotOdometry.qos, dds::QosProfile::kReliableHistory);
  EXPECT_EQ(topics::kRobotScan.qos, dds::QosProfile::kReliableHistory);
  EXPECT_EQ(dds::type_name(dds::TypeId::kOccupancyGrid), "sensornet::msg::OccupancyGrid");
}

TEST(Time, NanosecondsRoundTripIncludingBeforeTheEpoch) {
  for (int64_t ns :
       {int64_t{0}, int64_t{1'700'000'000'123'456'789}, int64_t{-1}, int64_t{-1'500'000'000}}) {
    const Time t = Time::from_nanoseconds(ns);
    EXPECT_LT(t.nanosec, 1'000'000'000U);
    EXPECT_EQ(t.nanoseconds(), ns);
  }
}

class Dispatch : public ::testing::TestWithParam<dds::Vendor> {};

// Callbacks run on the thread that calls spin_once(), never on a vendor thread.
TEST_P(Dispatch, CallbacksRunOnTheSpinningThread) {
  testing::DomainLease domain;
  dds::ParticipantOptions o = testing::loopback_options(GetParam(), domain.id());
  dds::Participant participant(o);
  auto writer = participant.create_writer(topics::kSensorPose);
  auto reader = participant.create_reader(topics::kSensorPose);
  ASSERT_TRUE(writer.wait_for_matched(1, 30s));
  std::vector<std::thread::id> threads;
  reader.on_sample([&](const dds::Sample<SensorPoseEstimate>& s) {
    threads.push_back(std::this_thread::get_id());
    EXPECT_EQ(s.data.sensor_id, "s7");
    EXPECT_GT(s.info.source_timestamp_ns, 0);
  });
  SensorPoseEstimate e;
  e.sensor_id = "s7";
  writer.write(e);
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (threads.empty() && std::chrono::steady_clock::now() < deadline) {
    participant.spin_once(100ms);
  }
  ASSERT_EQ(threads.size(), 1U);
  EXPECT_EQ(threads[0], std::this_thread::get_id());
}

// ReaderOptions::on_vendor_thread: the callback runs as each sample arrives, with nobody
// spinning; samples that came before the callback was set wait for
// spin_once() as before, and none is lost or run twice.
TEST_P(Dispatch, VendorThreadCallbacksRunWithoutSpinning) {
  testing::DomainLease domain;
  dds::Participant participant(testing::loopback_options(GetParam(), domain.id()));
  auto writer = participant.create_writer(topics::kSensorPose);
  auto reader = participant.create_reader(topics::kSensorPose, {.on_vendor_thread = true});
  ASSERT_TRUE(writer.wait_for_matched(1, 30s));
  SensorPoseEstimate e;
  e.sensor_id = "early";
  writer.write(e);
  ASSERT_TRUE(reader.wait(30s));  // queued: no callback yet
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::pair<std::string, std::thread::id>> got;
  reader.on_sample([&](const dds::Sample<SensorPoseEstimate>& s) {
    std::lock_guard lock(mutex);
    got.emplace_back(s.data.sensor_id, std::this_thread::get_id());
    cv.notify_all();
  });
  // Written from another thread: a writer in this process may deliver inside write()
  // (both vendors do, within a process), so the callback runs there or on a vendor thread,
  // never on this one, which neither spins nor writes.
  std::thread([&] {
    for (const char* id : {"s1", "s2", "s3"}) {
      e.sensor_id = id;
      writer.write(e);
    }
  }).join();
  {
    std::unique_lock lock(mutex);
    ASSERT_TRUE(cv.wait_for(lock, 30s, [&] { return got.size() == 3; }));
    for (const auto& [id, thread] : got) EXPECT_NE(thread, std::this_thread::get_id()) << id;
    EXPECT_EQ(got[0].first, "s1");
    EXPECT_EQ(got[2].first, "s3");
  }
  // The early sample, on the spinning thread.
  EXPECT_EQ(participant.spin_once(0ms), 1U);
  std::lock_guard lock(mutex);
  ASSERT_EQ(got.size(), 4U);
  EXPECT_EQ(got[3].first, "early");
  EXPECT_EQ(got[3].second, std::this_thread::get_id());
  EXPECT_EQ(reader.received(), 4U);
  EXPECT_EQ(reader.dropped(), 0U);
}

// Entities may be destroyed in any order relative to their participant.
TEST_P(Dispatch, WritersAndReadersOutliveTheirParticipantSafely) {
  testing::DomainLease domain;
  dds::ParticipantOptions o = testing::loopback_options(GetParam(), domain.id());
  auto participant = std::make_unique<dds::Participant>(o);
  auto writer = participant->create_writer(topics::kStatus);
  auto reader = participant->create_reader(topics::kStatus);
  participant.reset();
  NodeStatus s;
  s.node_id = "n";
  writer.write(s);  // still valid: the vendor participant lives until its last entity
  SUCCEED();
}

// SampleInfo::publisher tells participants apart (issue 17: one sensor id from two places),
// is the same for two writers of one participant, and is the same value whichever vendor
// reads it.
TEST_P(Dispatch, ThePublisherNamesTheSendingParticipantOnBothVendors) {
  testing::DomainLease domain;
  dds::Participant a(testing::loopback_options(GetParam(), domain.id(), "a"));
  dds::Participant b(testing::loopback_options(GetParam(), domain.id(), "b"));
  dds::Participant same(testing::loopback_options(GetParam(), domain.id(), "same"));
  dds::Participant other(testing::loopback_options(dds::other(GetParam()), domain.id(), "other"));
  auto a1 = a.create_writer(topics::kStatus);
  auto a2 = a.create_writer(topics::kStatus);
  auto b1 = b.create_writer(topics::kStatus);
  std::map<std::string, std::set<uint64_t>> seen_same, seen_other;
  auto r_same = same.create_reader(topics::kStatus);
  auto r_other = other.create_reader(topics::kStatus);
  r_same.on_sample([&](const dds::Sample<NodeStatus>& x) {
    seen_same[x.data.node_id].insert(x.info.publisher);
  });
  r_other.on_sample([&](const dds::Sample<NodeStatus>& x) {
    seen_other[x.data.node_id].insert(x.info.publisher);
  });
  const auto status = [](const char* id) {
    NodeStatus st;
    st.node_id = id;
    return st;
  };
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while ((seen_same.size() < 3 || seen_other.size() < 3) &&
         std::chrono::steady_clock::now() < deadline) {
    a1.write(status("a1"));
    a2.write(status("a2"));
    b1.write(status("b1"));
    same.spin_once(50ms);
    other.spin_once(50ms);
  }
  for (const auto* seen : {&seen_same, &seen_other}) {
    ASSERT_EQ(seen->size(), 3U);
    for (const auto& [id, publishers] : *seen) {
      ASSERT_EQ(publishers.size(), 1U) << id;
      EXPECT_NE(*publishers.begin(), 0U) << id;
    }
    EXPECT_EQ(seen->at("a1"), seen->at("a2"));  // one participant
    EXPECT_NE(seen->at("a1"), seen->at("b1"));
  }
  EXPECT_EQ(seen_same, seen_other);  // the GUID prefix, read by either vendor
}

INSTANTIATE_TEST_SUITE_P(Vendors, Dispatch, testing::all_vendors(), testing::vendor_name);

}  // namespace
}  // namespace sensornet

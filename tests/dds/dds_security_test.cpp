// DDS Security on both vendors (issue 16): identities from `sensornet-pki`, the builtin
// plugins configured through dds::SecurityOptions. What a secured sensor publishes reaches a
// secured fusion_server of the same vendor; a participant without a certificate, or with
// one from another CA, neither receives nor injects anything; a sensor may not write a topic
// its permissions do not grant; a tampered or missing file stops the participant, named.
//
// Across vendors the handshake fails whenever the Fast DDS side begins it (the participant
// whose GUID, derived from its certificate's subject, is lower): Fast DDS 2.9 offers only
// DH+MODP-2048 and sends its key in a form Cyclone 0.10 cannot read ("Failed to convert octet
// sequence to ASN1 integer"; eProsima/Fast-DDS#3802, eclipse-cyclonedds/cyclonedds#1547).
// A pair works or fails by its subjects alone, so secured deployments run one vendor
// (docs/security.md).
//
// "Nothing arrives" is checked once the permitted reader, which joined after the intruder,
// has everything the writer sent and acknowledged: no sleeps.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "sensornet/dds/participant.hpp"
#include "sensornet/mcap/reader.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/pki_identity.hpp"
#include "sensornet/testing/test_domain.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// A deployment's PKI for `domain`, made by the tool users run (ctest runs each test in a
// process of its own: each makes its own, in a folder named after its domain).
fs::path make_pki(const fs::path& dir, const std::string& deployment, uint32_t domain) {
  return testing::make_pki(
      SENSORNET_PKI, dir,
      "deployment: " + deployment + "\ndomain: " + std::to_string(domain) +
          "\nprotection: encrypt\nnodes:\n"
          "  - {name: s1, role: sensor}\n  - {name: s2, role: sensor}\n"
          "  - {name: fusion, role: fusion}\n"
          "  - {name: recorder, role: recorder}\n  - {name: robot, role: robot}\n");
}

dds::ParticipantOptions secured(dds::Vendor v, uint32_t domain, const dds::SecurityOptions& s,
                                const char* name) {
  dds::ParticipantOptions o = testing::loopback_options(v, domain, name);
  o.security = s;
  return o;
}

class Security : public ::testing::TestWithParam<dds::Vendor> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sensornet-security-" + std::to_string(domain_.id()));
    fs::remove_all(dir_);  // what a failed run on this domain kept
    ours_ = make_pki(dir_ / "ours", "ours", domain_.id());
    theirs_ = make_pki(dir_ / "theirs", "theirs", domain_.id());  // another CA
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  const testing::DomainLease domain_;
  fs::path dir_, ours_, theirs_;
};

// Every participant but fusion_server's in a process of its own (dds_security_peer), as on
// devices. The intruders are of the same vendor (the strongest case: a foreign vendor would
// fail the handshake for the reason above): one with no certificate, and another
// deployment's sensor and fusion_server, whose certificates are valid but of another CA.
TEST_P(Security, OnlyAuthenticatedPermittedParticipantsExchangeSamples) {
  const dds::Vendor vendor = GetParam();
  const std::string v(dds::to_string(vendor));
  const std::string d = std::to_string(domain_.id());
  auto peer = [&](const char* node, const char* stamp, const char* count, const fs::path& pki) {
    std::vector<std::string> argv = {SENSORNET_SECURITY_PEER, v, d, node, stamp, count};
    if (!pki.empty()) argv.push_back(pki.string());
    return argv;
  };
  testing::ChildProcess open(peer("open", "100", "5", {}));
  testing::ChildProcess foreign_fusion(peer("fusion", "0", "0", theirs_));
  testing::ChildProcess foreign_sensor(peer("s1", "200", "5", theirs_));
  // Each intruder side works among itself: what it does not get below is refused, not late.
  ASSERT_EQ(open.read_line(), "ready");
  ASSERT_EQ(foreign_fusion.read_line(), "ready");
  ASSERT_EQ(foreign_sensor.read_line(), "ready") << "the other deployment never matched";

  dds::Participant fusion(
      secured(vendor, domain_.id(), testing::pki_identity(ours_, "fusion"), "fusion"));
  auto reader = fusion.create_reader(testing::kReliableScan, {.queue_capacity = 100});
  constexpr int kScans = 20;
  testing::ChildProcess sensor(peer("s1", "0", "20", ours_));
  ASSERT_EQ(sensor.read_line(), "ready") << "the secured pair never matched";
  // Everyone writes (the intruders fake scans of the same sensor) and has it acknowledged.
  for (auto* p : {&open, &foreign_fusion, &foreign_sensor, &sensor}) {
    ASSERT_EQ(::write(p->stdin_fd(), "write\n", 6), 6);
    ASSERT_EQ(p->read_line(), "written");
  }
  std::vector<int> got;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (got.size() < static_cast<std::size_t>(kScans) &&
         std::chrono::steady_clock::now() < deadline) {
    reader.wait(100ms);
    for (const auto& s : reader.take()) got.push_back(s.data.header.stamp.sec);
  }
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kScans));
  for (int i = 0; i < kScans; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], i);
  for (const auto& s : reader.take())
    ADD_FAILURE() << "an intruder's scan " << s.data.header.stamp.sec;
  EXPECT_EQ(reader.matched_writers(), 1) << "an intruder's writer matched fusion_server";
  // The intruders' readers hear their own side only, never the secured sensor's 0..19.
  // The readers report while every writer still lives (a writer that ends is unmatched).
  for (auto* p : {&open, &foreign_fusion}) ASSERT_EQ(::write(p->stdin_fd(), "report 5\n", 9), 9);
  EXPECT_EQ(open.read_line(), "matched 1 received 100 101 102 103 104");
  EXPECT_EQ(foreign_fusion.read_line(), "matched 1 received 200 201 202 203 204");
  for (auto* p : {&foreign_sensor, &sensor}) ASSERT_EQ(::write(p->stdin_fd(), "report\n", 7), 7);
  for (auto* p : {&open, &foreign_fusion, &foreign_sensor, &sensor}) EXPECT_EQ(p->wait(), 0);
}

// `sensornet-pki revoke` puts s1 on the CRL: a fusion_server given the CRL refuses s1 even
// with the key and signed permissions it kept (a copy made before the revocation), while s2
// goes on. (Without the CRL the old files are accepted until they expire: docs/security.md.)
//
// On Cyclone this once failed beside other tests with none of s2's scans arriving, when they
// went best effort: a secured Cyclone reader drops what it cannot decrypt yet, and a burst
// written right after the match can come before the keys (now reliable: kReliableScan).
class SecurityCrl : public Security {};

TEST_P(SecurityCrl, ARevokedSensorWithItsOldFilesIsRefusedWhereTheCrlIsGiven) {
  const std::string v(dds::to_string(GetParam()));
  const std::string d = std::to_string(domain_.id());
  const fs::path kept = dir_ / "kept";
  fs::create_directories(kept / "nodes");
  fs::copy(ours_ / "nodes" / "s1", kept / "nodes" / "s1", fs::copy_options::recursive);
  testing::ChildProcess revoke({SENSORNET_PKI, "revoke", ours_.string(), "s1"});
  const std::string said = revoke.read_all();
  ASSERT_EQ(revoke.wait(), 0) << said;

  dds::Participant fusion(
      secured(GetParam(), domain_.id(), testing::pki_identity(ours_, "fusion", true), "fusion"));
  auto reader = fusion.create_reader(testing::kReliableScan, {.queue_capacity = 100});
  testing::ChildProcess revoked({SENSORNET_SECURITY_PEER, v, d, "s1", "100", "5", kept.string()});
  testing::ChildProcess s2({SENSORNET_SECURITY_PEER, v, d, "s2", "0", "20", ours_.string()});
  ASSERT_EQ(s2.read_line(), "ready");
  ASSERT_EQ(::write(s2.stdin_fd(), "write\n", 6), 6);
  ASSERT_EQ(s2.read_line(), "written");
  std::vector<int> got;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (got.size() < 20U && std::chrono::steady_clock::now() < deadline) {
    reader.wait(100ms);
    for (const auto& s : reader.take()) got.push_back(s.data.header.stamp.sec);
  }
  EXPECT_EQ(got.size(), 20U);
  EXPECT_EQ(reader.matched_writers(), 1) << "the revoked sensor matched";
  ASSERT_EQ(::write(s2.stdin_fd(), "report\n", 7), 7);
  EXPECT_EQ(s2.wait(), 0);
}

// A sensor's permissions grant sensor/* and status only: a writer of fusion/sensor_pose is
// refused at creation, on both vendors, with the topic named.
TEST_P(Security, ASensorMayNotWriteTheFusionServersTopic) {
  const dds::Vendor sensor_vendor = GetParam();
  dds::Participant sensor(
      secured(sensor_vendor, domain_.id(), testing::pki_identity(ours_, "s1"), "sensor"));
  try {
    auto w = sensor.create_writer(topics::kSensorPose);
    FAIL() << "a sensor created a writer of " << topics::kSensorPose.name;
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find(topics::kSensorPose.name), std::string::npos) << e.what();
  }
  try {
    auto w = sensor.create_writer(topics::kRobotMap);
    FAIL() << "a sensor created a writer of " << topics::kRobotMap.name;
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find(topics::kRobotMap.name), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(sensor.create_writer(topics::kSensorMap));
}

// Whether a recording (uncompressed) holds the plaintext ranges of any of the peer's `count`
// scans (scan i's 100 ranges are all 1.5F + i): 16 of them in a row.
bool holds_plaintext_ranges(const fs::path& mcap, int count) {
  std::ifstream in(mcap, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (int i = 0; i < count; ++i) {
    std::string ranges;
    const float r = 1.5F + static_cast<float>(i);
    for (int k = 0; k < 16; ++k) ranges.append(reinterpret_cast<const char*>(&r), sizeof r);
    if (bytes.find(ranges) != std::string::npos) return true;
  }
  return false;
}

// What a recording of a secured run holds is what the recorder's identity may read:
// sensornet-record as the deployment's recorder gets every scan in plaintext; as robot_node
// (a role that reads the robot's inputs, not the sensors' scans) it records what robot_node
// may read, names sensor/scan as not permitted and holds no scan; with no certificate it
// holds nothing. The permitted recorder is the sensor's only match, so the scans are written
// once it listens; the others are stopped once it has some.
TEST_P(Security, ARecordingHoldsOnlyWhatItsIdentityMayRead) {
  const std::string v(dds::to_string(GetParam()));
  const std::string d = std::to_string(domain_.id());
  auto record = [&](const std::string& name, const std::string& identity) {
    std::vector<std::string> argv = {SENSORNET_RECORD,
                                     "-o",
                                     (dir_ / (name + ".mcap")).string(),
                                     "--compression",
                                     "none",
                                     "--dds",
                                     v,
                                     "--domain",
                                     d,
                                     "--loopback",
                                     "--progress",
                                     "0.1",
                                     "--duration",
                                     "120"};
    if (!identity.empty())
      argv.insert(argv.end(), {"--security", (ours_ / "nodes" / identity).string()});
    return argv;
  };
  const testing::ChildOptions merged{.stderr_to_stdout = true};
  testing::ChildProcess recorder(record("recorder", "recorder"), merged);
  testing::ChildProcess as_robot(record("as_robot", "robot"), merged);
  testing::ChildProcess intruder(record("intruder", ""), merged);
  std::string out_recorder, out_robot, out_intruder;
  for (auto [p, out] : {std::pair{&recorder, &out_recorder}, std::pair{&as_robot, &out_robot},
                        std::pair{&intruder, &out_intruder}})
    ASSERT_TRUE(p->read_until(" topics on ", *out)) << *out;
  constexpr int kScans = 20;
  testing::ChildProcess sensor(
      {SENSORNET_SECURITY_PEER, v, d, "s1", "0", std::to_string(kScans), ours_.string()});
  ASSERT_EQ(sensor.read_line(), "ready") << "the recorder never matched the sensor";
  ASSERT_EQ(::write(sensor.stdin_fd(), "write\n", 6), 6);
  ASSERT_EQ(sensor.read_line(), "written");
  // The scan topic is best effort, as sensors send it, and a Cyclone reader matched before
  // it has the writer's keys drops what it cannot decrypt yet (seen: a whole first burst):
  // the sensor sends another burst on each of the recorder's progress lines that still
  // shows nothing, and the recorder is stopped once it has any. The refusals below are not a
  // matter of time: the others' readers were refused at creation, or never authenticated.
  int bursts = 1;
  for (std::string line; (line = recorder.read_line()) != "";) {
    out_recorder += line + "\n";
    const auto end = line.find(" messages, ");
    if (!line.starts_with("record: ") || end == std::string::npos) continue;
    const auto start = line.rfind(' ', end - 1);
    if (std::stoul(line.substr(start + 1, end - start - 1)) > 0) break;
    if (bursts++ == 100) break;
    ASSERT_EQ(::write(sensor.stdin_fd(), "write\n", 6), 6);
    ASSERT_EQ(sensor.read_line(), "written");
  }
  for (auto* p : {&recorder, &as_robot, &intruder}) p->terminate();
  out_recorder += recorder.read_all();
  out_robot += as_robot.read_all();
  out_intruder += intruder.read_all();
  EXPECT_EQ(recorder.wait(), 0) << out_recorder;
  EXPECT_EQ(as_robot.wait(), 0) << out_robot;
  EXPECT_EQ(intruder.wait(), 0) << out_intruder;
  ASSERT_EQ(::write(sensor.stdin_fd(), "report\n", 7), 7);
  EXPECT_EQ(sensor.wait(), 0);

  auto scans = [&](const std::string& name) {
    mcap::Reader r(dir_ / (name + ".mcap"));
    return r.read_messages({.topics = {std::string(topics::kSensorScan.name)}}).size();
  };
  const std::size_t recorded = scans("recorder");
  EXPECT_GE(recorded, 1U) << bursts << " bursts\n" << out_recorder;
  EXPECT_LE(recorded, static_cast<std::size_t>(kScans * bursts));
  EXPECT_TRUE(holds_plaintext_ranges(dir_ / "recorder.mcap", kScans));
  EXPECT_EQ(scans("as_robot"), 0U);
  EXPECT_FALSE(holds_plaintext_ranges(dir_ / "as_robot.mcap", kScans));
  EXPECT_NE(out_robot.find("not recording " + std::string(topics::kSensorScan.name)),
            std::string::npos)
      << out_robot;
  EXPECT_EQ(out_robot.find("not recording " + std::string(topics::kRobotOdometry.name)),
            std::string::npos)
      << "robot_node's identity may read the odometry:\n"
      << out_robot;
  EXPECT_EQ(mcap::Reader(dir_ / "intruder.mcap").statistics().message_count, 0U);
  EXPECT_FALSE(holds_plaintext_ranges(dir_ / "intruder.mcap", kScans));
}

// A recorder under an identity that may read no topic at all (a sensor's) records nothing
// and says so, rather than running with no reader.
TEST_P(Security, ARecorderWhoseIdentityMayReadNothingStopsSayingSo) {
  testing::ChildProcess recorder(
      {SENSORNET_RECORD, "-o", (dir_ / "sensor.mcap").string(), "--dds",
       std::string(dds::to_string(GetParam())), "--domain", std::to_string(domain_.id()),
       "--loopback", "--quiet", "--security", (ours_ / "nodes" / "s1").string()},
      {.stderr_to_stdout = true});
  const std::string out = recorder.read_all();
  EXPECT_EQ(recorder.wait(), 1) << out;
  EXPECT_NE(out.find("this identity's permissions grant none of the"), std::string::npos) << out;
}

INSTANTIATE_TEST_SUITE_P(Vendors, Security,
                         ::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds),
                         [](const auto& p) { return std::string(dds::to_string(p.param)); });

INSTANTIATE_TEST_SUITE_P(Vendors, SecurityCrl,
                         ::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds),
                         [](const auto& p) { return std::string(dds::to_string(p.param)); });

// Files: a missing one, a wrong one and a tampered permissions document stop the participant
// with the file named (the vendors' own errors name none).
class SecurityFiles : public ::testing::TestWithParam<dds::Vendor> {};

TEST_P(SecurityFiles, AMissingWrongOrTamperedFileStopsTheParticipantNamingIt) {
  const testing::DomainLease domain;
  const fs::path dir =
      fs::temp_directory_path() / ("sensornet-security-files-" + std::to_string(domain.id()));
  const fs::path pki = make_pki(dir, "files", domain.id());
  auto error_of = [&](const dds::SecurityOptions& s) -> std::string {
    try {
      dds::Participant p(secured(GetParam(), domain.id(), s, "node"));
      return "";
    } catch (const dds::DdsError& e) {
      return e.what();
    }
  };
  dds::SecurityOptions s = testing::pki_identity(pki, "s1");
  EXPECT_EQ(error_of(s), "") << "the untouched identity";
  dds::SecurityOptions missing = s;
  missing.private_key = (dir / "nowhere.pem").string();
  EXPECT_NE(
      error_of(missing).find("dds.security.private_key: cannot read '" + missing.private_key + "'"),
      std::string::npos)
      << error_of(missing);
  dds::SecurityOptions swapped = s;
  swapped.certificate = s.private_key;
  EXPECT_NE(error_of(swapped).find("dds.security.certificate"), std::string::npos);
  // One letter of the signed permissions changed: the signature no longer holds.
  const fs::path tampered = dir / "tampered.p7s";
  std::ifstream in(s.permissions, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("<topic>sensornet/sensor/scan</topic>");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 36, "<topic>sensornet/fusion/*</topic>   ");
  std::ofstream(tampered, std::ios::binary) << text;
  dds::SecurityOptions forged = s;
  forged.permissions = tampered.string();
  const std::string e = error_of(forged);
  EXPECT_NE(e.find("cannot create participant"), std::string::npos) << e;
  EXPECT_NE(e.find(tampered.string()), std::string::npos) << e;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Vendors, SecurityFiles,
                         ::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds),
                         [](const auto& p) { return std::string(dds::to_string(p.param)); });

}  // namespace
}  // namespace sensornet

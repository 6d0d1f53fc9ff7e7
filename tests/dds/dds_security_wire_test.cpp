// What DDS Security's payload encryption is for: someone on the building's network who
// captures the traffic learns nothing of the scans (docs/security.md). dds_security_test
// shows who may exchange samples; only the bytes on the wire show what an eavesdropper gets,
// and a governance document that asks for encryption without the vendor applying it would
// pass every other test. So, on each vendor, a secured sensor (one process) sends scans to a
// secured fusion_server (another), over UDP (shared memory off: Fast DDS would otherwise
// take it between processes and the wire would be empty whatever the governance says), while
// this process captures every packet on loopback in a network namespace of its own (nothing
// else on it) and searches them for any 16 consecutive bytes of the scans' ranges.
//
// With `protection: encrypt` no packet holds any of them, though the capture holds at least
// as many bytes as the ranges sent and the reader got every scan. The contrasts show that the
// capture and the search would see the ranges if they were there: `protection: sign` (signed,
// not hidden), `protection: none` (authentication and access control only) and no security
// at all each carry every scan's whole ranges in plaintext. The ranges are pseudo-random
// floats, so no 16 of their bytes turn up elsewhere by chance. Skipped without
// CAP_SYS_ADMIN (a new network namespace) or CAP_NET_RAW.
//
// The scans go with reliable QoS on the scan topic (its own is best effort), so that the
// writer's acknowledgement ends the exchange and a lost datagram cannot make the reader's
// count a matter of luck; the protection the governance asks for is per topic, whatever the
// QoS.
//
//   dds_security_wire_test                                  the tests
//   dds_security_wire_test --peer writer|reader VENDOR DOMAIN PKI|-
//       the sensor (s1, writes the scans) or fusion_server (fusion, receives them), with
//       PKI's identity or none ("-"): prints "matched" once its endpoint matched; the writer
//       writes the scans on a line on stdin, waits for their acks and prints "written"; the
//       reader prints "received N" once it has every scan (or after 60 s), each checked;
//       both end when stdin closes.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_set>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/loopback_namespace.hpp"
#include "sensornet/testing/pki_identity.hpp"
#include "sensornet/testing/test_domain.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
bool g_in_namespace = false;
std::string g_self;

constexpr int kScans = 20;
constexpr std::size_t kBeams = 360;  // a 1-degree lidar: 1440 bytes of ranges a scan
constexpr std::size_t kWindow = 16;  // bytes: the run of ranges searched for
const char* const kNoPki = "-";

// Scan i's ranges: pseudo-random floats in [0.5, 20.5) m (valid ranges, 23 random mantissa
// bits each), different for every scan and beam.
std::vector<float> ranges_of(int scan) {
  std::vector<float> r(kBeams);
  for (std::size_t j = 0; j < kBeams; ++j) {
    uint64_t z = ((static_cast<uint64_t>(scan) << 32) | j) + 0x9E3779B97F4A7C15ULL;  // splitmix64
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    r[j] = 0.5F + 20.0F * static_cast<float>(z >> 40) / static_cast<float>(1U << 24);
  }
  return r;
}

// The bytes of scan i's ranges as CDR puts them on the wire: the sender's native order, which
// both vendors write (little-endian on every platform sensornet runs on).
std::string ranges_bytes(int scan) {
  const std::vector<float> r = ranges_of(scan);
  return std::string(reinterpret_cast<const char*>(r.data()), r.size() * sizeof(float));
}

LaserScan scan(int i) {
  LaserScan s;
  s.sensor_id = "s1";
  s.header.stamp.sec = i;
  s.header.frame_id = "s1";
  s.angle_min = -3.1415927F;
  s.angle_increment = 2 * 3.1415927F / static_cast<float>(kBeams);
  s.scan_time = 0.1F;
  s.range_min = 0.1F;
  s.range_max = 30.0F;
  s.ranges = ranges_of(i);
  return s;
}

int peer(const std::string& role, const char* vendor, const char* domain, const std::string& pki) {
  try {
    dds::ParticipantOptions o = testing::loopback_options(
        dds::parse_vendor(vendor), static_cast<uint32_t>(std::stoul(domain)), "wire_" + role);
    o.transport.shared_memory = false;  // Fast DDS would take shared memory between processes
    if (pki != kNoPki) o.security = testing::pki_identity(pki, role == "writer" ? "s1" : "fusion");
    dds::Participant participant(o);
    const dds::QosSettings qos = dds::qos_settings(dds::QosProfile::kReliableStream);
    std::string line;
    if (role == "writer") {
      auto writer = participant.create_writer<LaserScan>(topics::kSensorScan.name, qos);
      if (!writer.wait_for_matched(1, 60s)) throw std::runtime_error("never matched a reader");
      std::printf("matched\n");
      std::fflush(stdout);
      if (!std::getline(std::cin, line)) return 1;
      for (int i = 0; i < kScans; ++i) writer.write(scan(i));
      if (!writer.wait_for_acks(60s)) throw std::runtime_error("the scans were not acknowledged");
      std::printf("written\n");
      std::fflush(stdout);
    } else {
      auto reader = participant.create_reader<LaserScan>(topics::kSensorScan.name, qos,
                                                         {.queue_capacity = 2 * kScans});
      if (!reader.wait_for_matched(1, 60s)) throw std::runtime_error("never matched a writer");
      std::printf("matched\n");
      std::fflush(stdout);
      std::set<int> got;
      const auto deadline = std::chrono::steady_clock::now() + 60s;
      while (got.size() < static_cast<std::size_t>(kScans) &&
             std::chrono::steady_clock::now() < deadline) {
        reader.wait(100ms);
        for (const auto& s : reader.take()) {
          const int i = s.data.header.stamp.sec;
          if (i < 0 || i >= kScans || s.data.ranges != ranges_of(i))
            throw std::runtime_error("scan " + std::to_string(i) + " arrived changed");
          got.insert(i);
        }
      }
      std::printf("received %zu\n", got.size());
      std::fflush(stdout);
    }
    while (std::getline(std::cin, line)) {
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_security_wire_test --peer %s: %s\n", role.c_str(), e.what());
    return 1;
  }
}

// Every IPv4 packet that arrives on loopback, kept, captured on a thread of its own from
// start() to stop() so that no packet waits in the socket while the test waits for a peer.
class Capture {
 public:
  Capture() { fd_ = testing::open_loopback_capture(64 << 20); }
  ~Capture() {
    stop();
    if (fd_ >= 0) ::close(fd_);
    if (wake_ >= 0) ::close(wake_);
  }
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;

  bool ok() const { return fd_ >= 0; }
  void start() {
    wake_ = ::eventfd(0, 0);
    thread_ = std::thread([this] {
      pollfd p[2] = {{fd_, POLLIN, 0}, {wake_, POLLIN, 0}};
      while (::poll(p, 2, -1) >= 0 && (p[1].revents & POLLIN) == 0) drain();
      drain();
    });
  }
  // Ends the capture; the number of packets the kernel dropped for want of room.
  unsigned stop() {
    if (!thread_.joinable()) return 0;
    const uint64_t one = 1;
    if (::write(wake_, &one, sizeof(one)) != sizeof(one)) std::abort();
    thread_.join();
    tpacket_stats st{};
    socklen_t len = sizeof(st);
    ::getsockopt(fd_, SOL_PACKET, PACKET_STATISTICS, &st, &len);
    return st.tp_drops;
  }

  std::vector<std::string> packets;  // each IP packet, headers included
  std::size_t udp_payload_bytes = 0;

 private:
  void drain() {
    std::vector<char> buf(1 << 17);
    for (;;) {
      sockaddr_ll from{};
      socklen_t len = sizeof(from);
      const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), MSG_DONTWAIT,
                                   reinterpret_cast<sockaddr*>(&from), &len);
      if (n < 0) return;
      if (from.sll_pkttype == PACKET_OUTGOING) continue;  // the same packet, arriving, follows
      packets.emplace_back(buf.data(), static_cast<std::size_t>(n));
      iphdr ip;
      if (static_cast<std::size_t>(n) < sizeof(ip)) continue;
      std::memcpy(&ip, buf.data(), sizeof(ip));
      const std::size_t header = std::size_t{ip.ihl} * 4;
      udphdr udp;
      if (ip.protocol != IPPROTO_UDP || static_cast<std::size_t>(n) < header + sizeof(udp))
        continue;
      std::memcpy(&udp, buf.data() + header, sizeof(udp));
      udp_payload_bytes += ntohs(udp.len) - sizeof(udp);
    }
  }

  int fd_ = -1;
  int wake_ = -1;
  std::thread thread_;
};

// What the capture holds of the scans' ranges.
struct Wire {
  std::size_t packets = 0;
  std::size_t udp_payload_bytes = 0;
  unsigned dropped = 0;
  std::size_t packets_with_ranges = 0;  // holding any 16 consecutive bytes of any scan's ranges
  std::size_t runs = 0;                 // such runs, at every byte offset of every packet
  int whole_scans = 0;                  // scans whose whole ranges lie in one packet
};

Wire search(const Capture& c, unsigned dropped) {
  std::vector<std::string> ranges;
  for (int i = 0; i < kScans; ++i) ranges.push_back(ranges_bytes(i));
  std::unordered_set<std::string_view> runs;  // every run of kWindow bytes starting at a float
  for (const std::string& r : ranges)
    for (std::size_t at = 0; at + kWindow <= r.size(); at += sizeof(float))
      runs.insert(std::string_view(r).substr(at, kWindow));
  Wire w{c.packets.size(), c.udp_payload_bytes, dropped};
  std::vector<bool> whole(kScans, false);
  for (const std::string& p : c.packets) {
    std::size_t here = 0;
    for (std::size_t at = 0; at + kWindow <= p.size(); ++at)
      here += runs.count(std::string_view(p).substr(at, kWindow));
    w.runs += here;
    if (here == 0) continue;
    ++w.packets_with_ranges;
    for (int i = 0; i < kScans; ++i)
      whole[static_cast<std::size_t>(i)] = whole[static_cast<std::size_t>(i)] ||
                                           p.find(ranges[static_cast<std::size_t>(i)]) != p.npos;
  }
  w.whole_scans = static_cast<int>(std::count(whole.begin(), whole.end(), true));
  return w;
}

class SecurityWire : public ::testing::TestWithParam<dds::Vendor> {
 protected:
  void SetUp() override {
    if (!g_in_namespace) GTEST_SKIP() << "no network namespace of its own (needs CAP_SYS_ADMIN)";
    if (!Capture().ok()) GTEST_SKIP() << "no packet capture (needs CAP_NET_RAW)";
    dir_ = fs::temp_directory_path() / ("sensornet-security-wire-" + std::to_string(domain_.id()));
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // A deployment of one sensor and fusion_server whose governance asks for `protection`.
  fs::path make_pki(const char* protection) {
    return testing::make_pki(SENSORNET_PKI, dir_,
                             "deployment: wire\ndomain: " + std::to_string(domain_.id()) +
                                 "\nprotection: " + protection +
                                 "\nnodes:\n  - {name: s1, role: sensor}\n"
                                 "  - {name: fusion, role: fusion}\n");
  }

  // The scans from the sensor's process to fusion_server's, captured from before either
  // starts until both have ended; `protection` null: no security.
  void exchange(const char* protection, Wire& wire) {
    const std::string pki = protection ? make_pki(protection).string() : kNoPki;
    const std::string v(dds::to_string(GetParam()));
    const std::string d = std::to_string(domain_.id());
    Capture capture;
    ASSERT_TRUE(capture.ok()) << "AF_PACKET: " << std::strerror(errno);
    capture.start();
    {
      testing::ChildProcess reader({g_self, "--peer", "reader", v, d, pki});
      testing::ChildProcess writer({g_self, "--peer", "writer", v, d, pki});
      ASSERT_EQ(reader.read_line(), "matched");
      ASSERT_EQ(writer.read_line(), "matched");
      ASSERT_EQ(::write(writer.stdin_fd(), "write\n", 6), 6);
      ASSERT_EQ(writer.read_line(), "written");
      ASSERT_EQ(reader.read_line(), "received " + std::to_string(kScans));
      ::close(writer.stdin_fd());
      ::close(reader.stdin_fd());
      EXPECT_EQ(writer.wait(), 0);
      EXPECT_EQ(reader.wait(), 0);
    }
    const unsigned dropped = capture.stop();
    wire = search(capture, dropped);
    std::printf(
        "protection %s: %zu packets, %zu B of UDP payload, %u dropped; %zu packets hold ranges "
        "(%zu runs of %zu B), %d of %d scans whole\n",
        protection ? protection : "off (no security)", wire.packets, wire.udp_payload_bytes,
        wire.dropped, wire.packets_with_ranges, wire.runs, kWindow, wire.whole_scans, kScans);
    EXPECT_EQ(wire.dropped, 0U) << "the capture missed packets";
    EXPECT_GE(wire.udp_payload_bytes, std::size_t{kScans} * kBeams * sizeof(float))
        << "fewer bytes on the wire than the ranges sent";
  }

  const testing::DomainLease domain_;
  fs::path dir_;
};

TEST_P(SecurityWire, EncryptedScansShowNoByteRunOfTheirRanges) {
  Wire w;
  ASSERT_NO_FATAL_FAILURE(exchange("encrypt", w));
  EXPECT_EQ(w.packets_with_ranges, 0U);
  EXPECT_EQ(w.runs, 0U);
}

TEST_P(SecurityWire, SignedScansShowTheirRangesInPlaintext) {
  Wire w;
  ASSERT_NO_FATAL_FAILURE(exchange("sign", w));
  EXPECT_GT(w.packets_with_ranges, 0U);
  EXPECT_EQ(w.whole_scans, kScans);
}

TEST_P(SecurityWire, AuthenticatedOnlyScansShowTheirRangesInPlaintext) {
  Wire w;
  ASSERT_NO_FATAL_FAILURE(exchange("none", w));
  EXPECT_GT(w.packets_with_ranges, 0U);
  EXPECT_EQ(w.whole_scans, kScans);
}

TEST_P(SecurityWire, UnsecuredScansShowTheirRangesInPlaintext) {
  Wire w;
  ASSERT_NO_FATAL_FAILURE(exchange(nullptr, w));
  EXPECT_GT(w.packets_with_ranges, 0U);
  EXPECT_EQ(w.whole_scans, kScans);
}

INSTANTIATE_TEST_SUITE_P(Vendors, SecurityWire,
                         ::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds),
                         [](const auto& p) { return std::string(dds::to_string(p.param)); });

}  // namespace
}  // namespace sensornet

int main(int argc, char** argv) {
  if (argc == 6 && std::string(argv[1]) == "--peer")
    return sensornet::peer(argv[2], argv[3], argv[4], argv[5]);
  sensornet::g_self = std::filesystem::read_symlink("/proc/self/exe").string();
  ::testing::InitGoogleTest(&argc, argv);
  // gtest_discover_tests lists the tests without running them: no namespace needed for that.
  if (!::testing::GTEST_FLAG(list_tests))
    sensornet::g_in_namespace = sensornet::testing::enter_loopback_namespace();
  return RUN_ALL_TESTS();
}

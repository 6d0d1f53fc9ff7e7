// Large samples go on the wire in datagrams that fit the path MTU, on both vendors, with the
// limit derived from the interface (TransportOptions::max_message_bytes = 0). The test runs in
// a network namespace of its own whose loopback has Ethernet's MTU (1500), captures every
// packet on it (AF_PACKET) while another process sends a 58 kB map (a sensor's local map) and
// checks that the map arrives whole and that no datagram needed IP fragmentation: no IP
// fragment, no packet over 1500 bytes. The contrast, with the old 64 kB limit forced, does
// show IP fragments, so the capture sees what it checks. Skipped without CAP_SYS_ADMIN (a new
// network namespace) or CAP_NET_RAW.
//
//   dds_fragment_test                           the tests
//   dds_fragment_test --peer VENDOR DOMAIN MAX  writes the map until a line on stdin

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <netinet/ip.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/dds/path_mtu.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/loopback_namespace.hpp"
#include "sensornet/testing/test_domain.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
constexpr int kMtu = 1500;
bool g_in_namespace = false;
std::string g_self;

// A sensor's local map: 240 x 240 cells (12 m at 5 cm), 57.6 kB, a pattern that a lost or
// misplaced fragment would change.
OccupancyGrid local_map() {
  OccupancyGrid m;
  m.map_id = "fragment-test";
  m.width = 240;
  m.height = 240;
  m.resolution = 0.05F;
  m.data.resize(std::size_t{m.width} * m.height);
  for (std::size_t i = 0; i < m.data.size(); ++i) m.data[i] = static_cast<int8_t>((i * 7) % 101);
  return m;
}

dds::ParticipantOptions options(dds::Vendor vendor, uint32_t domain, uint32_t max_message) {
  dds::ParticipantOptions o = testing::loopback_options(vendor, domain, "fragment");
  o.transport.shared_memory = false;  // Fast DDS would take shared memory between processes
  o.transport.max_message_bytes = max_message;
  return o;
}

int peer(const char* vendor, const char* domain, const char* max_message) {
  dds::Participant p(options(dds::parse_vendor(vendor), static_cast<uint32_t>(std::stoul(domain)),
                             static_cast<uint32_t>(std::stoul(max_message))));
  auto writer = p.create_writer(topics::kSensorMap);
  OccupancyGrid map = local_map();
  pollfd in{STDIN_FILENO, POLLIN, 0};
  while (::poll(&in, 1, 200) == 0) writer.write(map);  // latched: also republished
  return 0;
}

// Every IPv4 packet seen on loopback: its total length, and whether it is an IP fragment.
struct Capture {
  int fd = -1;
  int packets = 0;
  int fragments = 0;
  int largest = 0;
  Capture() { fd = testing::open_loopback_capture(); }
  ~Capture() {
    if (fd >= 0) ::close(fd);
  }
  void drain() {
    std::vector<uint8_t> buf(1 << 17);
    for (;;) {
      const ssize_t n = ::recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
      if (n < static_cast<ssize_t>(sizeof(iphdr))) return;
      iphdr h;
      std::memcpy(&h, buf.data(), sizeof(h));
      ++packets;
      largest = std::max(largest, static_cast<int>(ntohs(h.tot_len)));
      if ((ntohs(h.frag_off) & (IP_MF | IP_OFFMASK)) != 0) ++fragments;
    }
  }
};

using Pair = std::tuple<dds::Vendor, dds::Vendor>;  // writer's, reader's
class Fragments : public ::testing::TestWithParam<Pair> {
 protected:
  // Sends the map from another process with `max_message` (0: derived) and reads it here,
  // until it arrived whole (and, with `until_ip_fragment`, one IP fragment was seen: a map
  // first sent before the reader matched reaches it by retransmits, which both vendors keep
  // under 1.5 kB, and the peer republishes it every 200 ms).
  Capture exchange(uint32_t max_message, bool until_ip_fragment = false) {
    const auto [writer_vendor, reader_vendor] = GetParam();
    testing::DomainLease domain;
    Capture capture;
    EXPECT_GE(capture.fd, 0) << "AF_PACKET: " << std::strerror(errno);
    // Both ends alike: Fast DDS receives no datagram larger than its own limit.
    dds::Participant p(options(reader_vendor, domain.id(), max_message));
    auto reader = p.create_reader(topics::kSensorMap);
    testing::ChildProcess writer({g_self, "--peer", std::string(dds::to_string(writer_vendor)),
                                  std::to_string(domain.id()), std::to_string(max_message)});
    const OccupancyGrid sent = local_map();
    bool whole = false;
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (!(whole && (!until_ip_fragment || capture.fragments > 0)) &&
           std::chrono::steady_clock::now() < deadline) {
      reader.wait(100ms);
      capture.drain();
      for (auto& s : reader.take()) whole = whole || s.data.data == sent.data;
    }
    capture.drain();
    ::close(writer.stdin_fd());
    EXPECT_EQ(writer.wait(), 0);
    EXPECT_TRUE(whole) << "the 58 kB map never arrived whole";
    return capture;
  }
  void SetUp() override {
    if (!g_in_namespace) GTEST_SKIP() << "no network namespace of its own (needs CAP_SYS_ADMIN)";
    if (Capture().fd < 0) GTEST_SKIP() << "no packet capture (needs CAP_NET_RAW)";
  }
};

TEST_P(Fragments, AMapCrossesThePathInDatagramsThatFitTheMtu) {
  ASSERT_EQ(dds::udp_payload_limit({"127.0.0.1"}), uint32_t{kMtu} - dds::kIpv4UdpHeaders);
  const Capture c = exchange(0);
  std::printf("%d packets, largest %d B, %d IP fragments\n", c.packets, c.largest, c.fragments);
  EXPECT_GT(c.packets, 40);  // 58 kB in datagrams of at most 1.5 kB
  EXPECT_EQ(c.fragments, 0);
  EXPECT_LE(c.largest, kMtu);
}

TEST_P(Fragments, WithTheVendorsOwnLimitTheSameMapIsCutByIp) {
  const Capture c = exchange(65000, true);
  std::printf("%d packets, largest %d B, %d IP fragments\n", c.packets, c.largest, c.fragments);
  EXPECT_GT(c.fragments, 0);
}

std::string pair_name(const ::testing::TestParamInfo<Pair>& p) {
  return std::string(dds::to_string(std::get<0>(p.param))) + "_to_" +
         std::string(dds::to_string(std::get<1>(p.param)));
}

INSTANTIATE_TEST_SUITE_P(
    VendorPairs, Fragments,
    ::testing::Combine(::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds),
                       ::testing::Values(dds::Vendor::kFastDds, dds::Vendor::kCycloneDds)),
    pair_name);

}  // namespace
}  // namespace sensornet

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--peer")
    return sensornet::peer(argv[2], argv[3], argv[4]);
  sensornet::g_self = std::filesystem::read_symlink("/proc/self/exe").string();
  ::testing::InitGoogleTest(&argc, argv);
  // gtest_discover_tests lists the tests without running them: no namespace needed for that.
  if (!::testing::GTEST_FLAG(list_tests))
    sensornet::g_in_namespace = sensornet::testing::enter_loopback_namespace(sensornet::kMtu);
  return RUN_ALL_TESTS();
}

// One participant of dds_security_test, in a process of its own as on a device: Cyclone
// 0.10 applies the first participant's security to every participant of its domain in a
// process (a second identity's reader was "Not Allowed By Security"), and crashed holding
// secured and unsecured participants together.
//   dds_security_peer VENDOR DOMAIN NODE STAMP COUNT [PKI]
// NODE a sensor (s1, s2: a scan writer), fusion (a scan reader) with PKI's identity of that name,
// or open (no security: both). Prints "ready" once its writer has matched a reader (at once
// without a writer); on each "write" line on stdin writes COUNT scans stamped STAMP.. and
// waits for their acks ("written"); on "report N" prints its reader's matched writers and the
// stamps it received, once it has N of them.

#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/pki_identity.hpp"
#include "sensornet/testing/test_domain.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  using namespace std::chrono_literals;
  if (argc < 6) {
    std::fprintf(stderr, "usage: dds_security_peer VENDOR DOMAIN NODE STAMP COUNT [PKI]\n");
    return 2;
  }
  try {
    const std::string node = argv[3];
    const int stamp = std::stoi(argv[4]);
    const int count = std::stoi(argv[5]);
    dds::ParticipantOptions o = testing::loopback_options(
        dds::parse_vendor(argv[1]), static_cast<uint32_t>(std::stoul(argv[2])), "peer_" + node);
    if (argc > 6) o.security = testing::pki_identity(argv[6], node);
    dds::Participant participant(o);
    std::optional<dds::Writer<LaserScan>> writer;
    std::optional<dds::Reader<LaserScan>> reader;
    if (node != "fusion") writer.emplace(participant.create_writer(testing::kReliableScan));
    if (node == "fusion" || node == "open")
      reader.emplace(participant.create_reader(testing::kReliableScan, {.queue_capacity = 100}));
    if (writer && !writer->wait_for_matched(1, 60s))
      throw std::runtime_error("its writer never matched a reader");
    std::printf("ready\n");
    std::fflush(stdout);
    std::string line;
    while (std::getline(std::cin, line) && line.starts_with("write")) {
      for (int i = 0; writer && i < count; ++i) {
        LaserScan s;
        s.sensor_id = "s1";
        s.header.stamp.sec = stamp + i;
        s.ranges.assign(100, 1.5F + static_cast<float>(i));
        writer->write(s);
      }
      if (writer && !writer->wait_for_acks(60s))
        throw std::runtime_error("its scans were not acknowledged");
      std::printf("written\n");
      std::fflush(stdout);
    }
    // "report N": acknowledged is not yet handed over, so wait (30 s at most) for N samples.
    const std::size_t expected = line.size() > 7 ? std::stoul(line.substr(7)) : 0;
    std::string got;
    std::size_t n = 0;
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (reader && (n < expected || n == 0) && std::chrono::steady_clock::now() < deadline) {
      reader->wait(expected == 0 ? 0ms : 100ms);
      for (const auto& s : reader->take()) {
        got += " " + std::to_string(s.data.header.stamp.sec);
        ++n;
      }
      if (expected == 0) break;
    }
    std::printf("matched %d received%s\n", reader ? reader->matched_writers() : 0, got.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_security_peer: %s\n", e.what());
    return 1;
  }
}

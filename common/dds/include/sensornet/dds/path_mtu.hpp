#pragma once
// The largest UDP datagram a participant can send without IP fragmentation. A datagram cut
// into k IP fragments is lost when any one is (1 - (1 - p)^k: 40 fragments at 10 % loss,
// 98 %), and the vendors repair whole datagrams, so large samples must be fragmented by
// RTPS (DATA_FRAG, RTPS 2.5 8.3.7.3) into datagrams that fit the path MTU.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sensornet::dds {

inline constexpr uint32_t kIpv4UdpHeaders = 20 + 8;

// The smallest MTU of the interfaces the participant uses, less the IPv4 and UDP headers.
// `interfaces` are IPv4 addresses (TransportOptions::interfaces); empty: every interface
// that is up and has an IPv4 address, loopback counted only when no other is up. nullopt
// when none is found (an address no interface has).
std::optional<uint32_t> udp_payload_limit(const std::vector<std::string>& interfaces);

}  // namespace sensornet::dds

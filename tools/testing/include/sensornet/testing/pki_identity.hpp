#pragma once
// The security options of one node of a `sensornet-pki` deployment: the files of its folder
// OUT/nodes/NAME (docs/security.md), for the tests and their peer processes.

#include <filesystem>
#include <string>

#include "sensornet/dds/backend.hpp"
#include "sensornet/dds/topics.hpp"

namespace sensornet::testing {

inline dds::SecurityOptions pki_identity(const std::filesystem::path& pki, const std::string& node,
                                         bool with_crl = false) {
  dds::SecurityOptions s = dds::security_from_folder((pki / "nodes" / node).string());
  if (!with_crl) s.crl.clear();
  return s;
}

// The scan topic with reliable QoS (its own is best effort, as sensors send it): the
// security tests count what arrives and what is refused, and a datagram lost under load,
// or a first burst a secured Cyclone reader drops before it has the writer's keys, would
// make those counts luck. Permissions and protection are per topic name, whatever the QoS.
inline constexpr Topic<LaserScan> kReliableScan{topics::kSensorScan.name,
                                                dds::QosProfile::kReliableStream};

}  // namespace sensornet::testing

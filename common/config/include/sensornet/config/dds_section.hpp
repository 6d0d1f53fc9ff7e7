#pragma once
// The `dds:` section every node's YAML has, read and checked in one place.
//
//   dds:
//     vendor: ""        # fastdds or cyclonedds; "" = $SENSORNET_DDS, else fastdds
//     domain: 0         # 0..232
//     loopback: true    # 127.0.0.1 only, unicast discovery
//     peers: []         # unicast discovery peers
//     multicast: true   # SPDP and data multicast; false: only the peers (and those they
//                       #   announce to) are discovered: a building's sensors then find
//                       #   the servers they list, never each other
//     max_message_bytes: 0  # largest datagram; 0 = the interfaces' MTU less IP + UDP
//     participants_per_host: 32  # unicast discovery probes this many per peer address
//     discovery_server: ""  # "IP:PORT" of a Fast DDS Discovery Server; "" = simple discovery
//     shared_memory: true  # Fast DDS shared memory between participants of one host
//     security:         # DDS Security (docs/security.md); absent: off. A folder, all six, or none:
//       folder: ""          #   sensornet-pki's nodes/NAME: its six files (and its crl if there);
//                           #   any of the keys below set too replaces the folder's file
//       identity_ca: ""     #   sensornet-pki's nodes/NAME/identity_ca.pem
//       certificate: ""     #   nodes/NAME/cert.pem
//       private_key: ""     #   nodes/NAME/key.pem
//       permissions_ca: ""  #   nodes/NAME/permissions_ca.pem
//       governance: ""      #   nodes/NAME/governance.p7s
//       permissions: ""     #   nodes/NAME/permissions.p7s
//       crl: ""             #   optional: nodes/NAME/identity_ca.crl (revoked nodes refused)
//     (paths absolute or relative to the node's working directory)

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sensornet/config/config_node.hpp"

namespace sensornet::config {

struct DdsSection {
  std::string vendor;  // "" = $SENSORNET_DDS, else fastdds
  uint32_t domain = 0;
  bool loopback = true;
  std::vector<std::string> peers;
  bool multicast = true;               // dds::TransportOptions::multicast
  uint32_t max_message_bytes = 0;      // dds::TransportOptions::max_message_bytes
  int32_t participants_per_host = 32;  // dds::TransportOptions::max_participants_per_host
  std::string discovery_server;        // dds::TransportOptions::discovery_server
  bool shared_memory = true;           // dds::TransportOptions::shared_memory
  struct Security {                    // dds::SecurityOptions
    std::string identity_ca, certificate, private_key, permissions_ca, governance, permissions;
    std::string crl;     // optional
    std::string folder;  // dds::security_from_folder; the files set one by one win
  } security;
};

// Reads root["dds"]; errors name the key.
DdsSection read_dds_section(const ConfigNode& root, const DdsSection& defaults = {});

// The text of a config file; ConfigError naming the file when it cannot be read.
std::string read_config_text(const std::filesystem::path& file);

}  // namespace sensornet::config

#pragma once
// The DDS flags every node takes: --dds, --domain, --loopback, --peer, --participants-per-host,
// --discovery-server, --security.

#include <CLI/CLI.hpp>

#include <string>
#include <utility>
#include <vector>

#include "sensornet/config/dds_section.hpp"
#include "sensornet/dds/backend.hpp"
#include "sensornet/dds/vendor.hpp"

namespace sensornet::app {

struct DdsFlags {
  std::string vendor;  // empty: SENSORNET_DDS, else fastdds
  uint32_t domain = 0;
  bool loopback = false;
  std::vector<std::string> peers;
  int32_t participants_per_host = config::DdsSection{}.participants_per_host;
  std::string discovery_server;
  std::string security;  // a sensornet-pki node folder; empty: no security

  void add_to(CLI::App& cli) {
    cli.add_option("--dds", vendor,
                   "DDS vendor: fastdds or cyclonedds (default: $SENSORNET_DDS, else fastdds)")
        ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
    cli.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
    cli.add_flag("--loopback", loopback, "stay on 127.0.0.1 with unicast discovery (one machine)");
    cli.add_option("--peer", peers, "unicast discovery peer address (repeatable)");
    cli.add_option("--participants-per-host", participants_per_host,
                   "participants unicast discovery tries per peer address")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cli.add_option("--discovery-server", discovery_server,
                   "IP:PORT of a Fast DDS Discovery Server (default: simple discovery)");
    cli.add_option("--security", security,
                   "DDS Security: this node's folder made by sensornet-pki (OUT/nodes/NAME: "
                   "its certificate, key, signed permissions and governance; docs/security.md)")
        ->check(CLI::ExistingDirectory);
  }

  dds::ParticipantOptions participant_options(const std::string& name) const;
};

// A node's `dds:` config section as participant options.
inline dds::ParticipantOptions participant_options(const config::DdsSection& d,
                                                   const std::string& name) {
  dds::ParticipantOptions o;
  o.vendor = d.vendor.empty() ? dds::vendor_from_environment() : dds::parse_vendor(d.vendor);
  o.domain_id = d.domain;
  o.name = name;
  if (d.loopback) o.transport = dds::TransportOptions::loopback();
  for (const auto& p : d.peers) o.transport.peers.push_back(p);
  if (!d.multicast) o.transport.multicast = false;
  o.transport.max_message_bytes = d.max_message_bytes;
  o.transport.max_participants_per_host = d.participants_per_host;
  o.transport.discovery_server = d.discovery_server;
  o.transport.shared_memory = d.shared_memory;
  const auto& z = d.security;
  if (!z.folder.empty()) o.security = dds::security_from_folder(z.folder);
  const std::pair<const std::string*, std::string*> files[] = {
      {&z.identity_ca, &o.security.identity_ca},
      {&z.certificate, &o.security.certificate},
      {&z.private_key, &o.security.private_key},
      {&z.permissions_ca, &o.security.permissions_ca},
      {&z.governance, &o.security.governance},
      {&z.permissions, &o.security.permissions},
      {&z.crl, &o.security.crl}};
  for (const auto& [set, file] : files)
    if (!set->empty()) *file = *set;
  return o;
}

inline dds::ParticipantOptions DdsFlags::participant_options(const std::string& name) const {
  config::DdsSection d;
  d.vendor = vendor;
  d.domain = domain;
  d.loopback = loopback;
  d.peers = peers;
  d.participants_per_host = participants_per_host;
  d.discovery_server = discovery_server;
  d.security.folder = security;
  return app::participant_options(d, name);
}

}  // namespace sensornet::app

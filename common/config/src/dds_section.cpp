#include "sensornet/config/dds_section.hpp"

#include <fstream>
#include <sstream>
#include <utility>

namespace sensornet::config {

DdsSection read_dds_section(const ConfigNode& root, const DdsSection& defaults) {
  const ConfigNode dds = root["dds"];
  DdsSection o = defaults;
  o.vendor = dds.get<std::string>("vendor", o.vendor, [](const std::string& v) {
    return v.empty() || v == "fastdds" || v == "cyclonedds"
               ? std::string()
               : "must be one of , fastdds, cyclonedds (is '" + v + "')";
  });
  o.domain = dds.get<uint32_t>("domain", o.domain, [](const uint32_t& d) {
    return d <= 232 ? std::string() : std::string("must be in [0, 232]");
  });
  o.loopback = dds.get("loopback", o.loopback);
  o.peers = dds.get("peers", o.peers);
  o.multicast = dds.get("multicast", o.multicast);
  if (!o.multicast && !o.loopback && o.peers.empty())
    throw ConfigError(dds.path() +
                      ".multicast: is false, but no peers are listed: nothing would be "
                      "discovered");
  o.max_message_bytes =
      dds.get<uint32_t>("max_message_bytes", o.max_message_bytes, [](const uint32_t& b) {
        // Below 576 B (the smallest datagram IPv4 hosts must take) RTPS fragments would be
        // mostly headers; above 65500 B the vendors' UDP transports refuse it.
        return b == 0 || (b >= 576 && b <= 65500) ? std::string()
                                                  : std::string("must be 0 or in [576, 65500]");
      });
  o.participants_per_host =
      dds.get<int32_t>("participants_per_host", o.participants_per_host, [](const int32_t& n) {
        // Each index is a pair of ports, 250 ports per domain: past 120 the ports of one
        // domain run into the next's (fine on a host that uses one domain).
        return n >= 1 && n <= 1000 ? std::string() : std::string("must be in [1, 1000]");
      });
  o.shared_memory = dds.get("shared_memory", o.shared_memory);
  o.discovery_server =
      dds.get<std::string>("discovery_server", o.discovery_server, [](const std::string& a) {
        const auto colon = a.rfind(':');
        return a.empty() || (colon != std::string::npos && colon > 0 && colon + 1 < a.size())
                   ? std::string()
                   : "must be \"IP:PORT\" or \"\" (is '" + a + "')";
      });
  const ConfigNode sec = dds["security"];
  auto& z = o.security;
  const std::pair<const char*, std::string*> files[] = {
      {"identity_ca", &z.identity_ca}, {"certificate", &z.certificate},
      {"private_key", &z.private_key}, {"permissions_ca", &z.permissions_ca},
      {"governance", &z.governance},   {"permissions", &z.permissions}};
  bool any = false;
  for (const auto& [key, value] : files) {
    *value = sec.get<std::string>(key, *value);
    any = any || !value->empty();
  }
  z.crl = sec.get<std::string>("crl", z.crl);
  z.folder = sec.get<std::string>("folder", z.folder);
  if (!any && !z.crl.empty() && z.folder.empty())
    throw ConfigError(sec.path() + ".crl: is set, but none of the six files of " + sec.path());
  // Half a security section would start a node that trusts nobody, or no one at all. With a
  // folder, the files set one by one replace the folder's.
  for (const auto& [key, value] : files) {
    if (any && z.folder.empty() && value->empty())
      throw ConfigError(sec.path() + "." + key + ": is required when any of " + sec.path() +
                        " is set (all six files, or a folder, or none)");
  }
  return o;
}

std::string read_config_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace sensornet::config

#include "sensornet/config/dds_section.hpp"

#include <fstream>
#include <sstream>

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

#include "sensornet/dds/vendor.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace sensornet::dds {

std::string_view to_string(Vendor vendor) {
  return vendor == Vendor::kFastDds ? "fastdds" : "cyclonedds";
}

Vendor parse_vendor(std::string_view text) {
  if (text == "fastdds" || text == "fast") return Vendor::kFastDds;
  if (text == "cyclonedds" || text == "cyclone") return Vendor::kCycloneDds;
  throw std::invalid_argument("unknown DDS vendor '" + std::string(text) +
                              "' (expected fastdds or cyclonedds)");
}

Vendor vendor_from_environment(Vendor fallback) {
  const char* value = std::getenv("SENSORNET_DDS");
  if (value == nullptr || *value == '\0') return fallback;
  try {
    return parse_vendor(value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("SENSORNET_DDS: ") + e.what());
  }
}

Vendor other(Vendor vendor) {
  return vendor == Vendor::kFastDds ? Vendor::kCycloneDds : Vendor::kFastDds;
}

}  // namespace sensornet::dds

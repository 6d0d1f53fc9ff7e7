#pragma once

#include <string_view>

namespace sensornet::dds {

// The DDS implementations sensornet runs on. Both are always built; one is chosen
// per participant at run time, and they interoperate on the wire.
enum class Vendor { kFastDds, kCycloneDds };

std::string_view to_string(Vendor vendor);

// Parses "fastdds" or "cyclonedds" (also "fast", "cyclone"); throws
// std::invalid_argument naming the text otherwise.
Vendor parse_vendor(std::string_view text);

// The vendor named by SENSORNET_DDS, or `fallback` when it is unset or empty.
// A set but unknown value throws std::invalid_argument naming the variable.
Vendor vendor_from_environment(Vendor fallback = Vendor::kFastDds);

// The other vendor: handy for interop tests and the smoke demo.
Vendor other(Vendor vendor);

}  // namespace sensornet::dds

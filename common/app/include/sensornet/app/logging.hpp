#pragma once
// One log format for every binary: time, level, node name, message (spdlog).

#include <string>
#include <string_view>

namespace sensornet::app {

// Levels: trace, debug, info, warn, error, critical, off. Throws
// std::invalid_argument naming an unknown level.
void setup_logging(std::string_view node_name, std::string_view level);

}  // namespace sensornet::app

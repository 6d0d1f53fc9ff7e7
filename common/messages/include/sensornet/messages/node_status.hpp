#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet {

enum class HealthLevel { kOk, kWarn, kError };

std::string_view to_string(HealthLevel level);

struct Counter {
  std::string name;
  uint64_t value = 0;
  bool operator==(const Counter&) const = default;
};

struct NodeStatus {
  Header header;
  std::string node_id;
  std::string role;
  std::string version;
  std::string vendor;
  double uptime_s = 0.0;
  HealthLevel health = HealthLevel::kOk;
  std::vector<Counter> counters;
  std::string last_error;
  bool operator==(const NodeStatus&) const = default;
};

}  // namespace sensornet

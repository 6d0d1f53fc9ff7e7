#pragma once
// Shared by the FusionDriver tests: a setup with no state, no saving, and status counters by
// name.

#include <gtest/gtest.h>

#include <string>

#include "sensornet/fusion_server/fusion_driver.hpp"

namespace sensornet::fusion_server::testing_support {

inline DriverSetup setup() {
  DriverSetup s;
  s.vendor = "none";
  s.resume = false;
  s.save_periodically = false;
  return s;
}

inline uint64_t counter(const NodeStatus& st, const std::string& name) {
  for (const Counter& c : st.counters)
    if (c.name == name) return c.value;
  ADD_FAILURE() << "no counter " << name;
  return 0;
}

}  // namespace sensornet::fusion_server::testing_support

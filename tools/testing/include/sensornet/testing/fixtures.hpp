#pragma once
// Deterministic samples of every topic type, different per key, so that a test
// can check a received sample field by field against what was sent.

#include <cstdint>
#include <string>

#include "sensornet/messages/messages.hpp"

namespace sensornet::testing {

struct FixtureOptions {
  uint32_t grid_width = 2000;  // OccupancyGrid size (the interop tests send 2000x2000)
  uint32_t grid_height = 2000;
};

template <class T>
T make_fixture(const std::string& key, const FixtureOptions& options = {});

}  // namespace sensornet::testing

#pragma once
// SampleInfo::publisher from a participant's GUID prefix (12 bytes: the same participant
// gives the same value whichever vendor reads it). FNV-1a; never 0 (0: unknown).

#include <cstddef>
#include <cstdint>

namespace sensornet::dds::detail {

inline uint64_t publisher_id(const uint8_t* guid_prefix) {
  uint64_t h = 14695981039346656037ULL;
  for (std::size_t i = 0; i < 12; ++i) {
    h ^= guid_prefix[i];
    h *= 1099511628211ULL;
  }
  return h == 0 ? 1 : h;
}

}  // namespace sensornet::dds::detail

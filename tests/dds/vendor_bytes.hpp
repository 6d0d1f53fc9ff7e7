#pragma once
// What each vendor's own serializer makes of a sample (tests only): Fast DDS through its
// PubSubType, Cyclone by writing locally and taking the serialized sample. Kept in two
// translation units because the two generators' headers share names and macros.

#include <cstdint>
#include <vector>

#include "sensornet/messages/messages.hpp"

namespace sensornet::testing {

template <class T>
std::vector<uint8_t> fastdds_bytes(const T& sample);

template <class T>
std::vector<uint8_t> cyclone_bytes(const T& sample, uint32_t domain);

}  // namespace sensornet::testing

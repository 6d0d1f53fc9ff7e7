#pragma once

#include <stdexcept>
#include <string>

namespace sensornet::dds {

// Thrown when a DDS entity cannot be created or used; the message names the
// vendor, the entity and the topic.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sensornet::dds

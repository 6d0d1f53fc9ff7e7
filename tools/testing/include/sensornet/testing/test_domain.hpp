#pragma once
// A DDS domain id no other test on this machine is using, held for the life of the
// object: tests take one each so that `ctest -j` runs them with no crosstalk.

#include <cstdint>
#include <string>

#include "sensornet/dds/participant.hpp"

namespace sensornet::testing {

class DomainLease {
 public:
  DomainLease();  // throws std::runtime_error when every id in the range is taken
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  uint32_t id() const { return id_; }

 private:
  uint32_t id_ = 0;
  int fd_ = -1;
};

// A participant of `vendor` on `domain` that talks over 127.0.0.1 only (unicast discovery):
// what every test and benchmark on one machine uses.
dds::ParticipantOptions loopback_options(dds::Vendor vendor, uint32_t domain,
                                         std::string name = {});

}  // namespace sensornet::testing

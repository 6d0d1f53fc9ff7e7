#pragma once
// A DDS domain id no other test on this machine is using, held for the life of the
// object: tests take one each so that `ctest -j` runs them with no crosstalk.

#include <cstdint>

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

}  // namespace sensornet::testing

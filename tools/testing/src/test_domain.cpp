#include "sensornet/testing/test_domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace sensornet::testing {
namespace {
// Domains 0..99 are left to users and the demo; 232 is the last id whose RTPS
// ports fit in 16 bits.
constexpr uint32_t kFirst = 100;
constexpr uint32_t kLast = 232;
}  // namespace

DomainLease::DomainLease() {
  const std::string dir = "/tmp/sensornet-test-domains";
  ::mkdir(dir.c_str(), 0777);
  for (uint32_t id = kFirst; id <= kLast; ++id) {
    const std::string path = dir + "/" + std::to_string(id) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    // The kernel drops the lock when the process ends, however it ends.
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error("DomainLease: every test domain in [100, 232] is in use");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

dds::ParticipantOptions loopback_options(dds::Vendor vendor, uint32_t domain, std::string name) {
  dds::ParticipantOptions o;
  o.vendor = vendor;
  o.domain_id = domain;
  if (!name.empty()) o.name = std::move(name);
  o.transport = dds::TransportOptions::loopback();
  return o;
}

}  // namespace sensornet::testing

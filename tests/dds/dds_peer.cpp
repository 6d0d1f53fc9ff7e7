// The other process of the interop tests: one half of an exchange (writer or
// reader) on the vendor and domain it is told.
//   dds_peer --role write|read --vendor fastdds|cyclonedds --domain N
// A writer stops when a line arrives on stdin; a reader prints "ok" or "fail: ..."
// on stdout. Exit code 0 on success.

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "sensornet/testing/exchange.hpp"
#include "sensornet/testing/test_domain.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  std::string role;
  std::string vendor;
  uint32_t domain = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--role")
      role = argv[i + 1];
    else if (flag == "--vendor")
      vendor = argv[i + 1];
    else if (flag == "--domain")
      domain = static_cast<uint32_t>(std::stoul(argv[i + 1]));
  }
  try {
    dds::ParticipantOptions options =
        testing::loopback_options(dds::parse_vendor(vendor), domain, "dds_peer_" + role);
    dds::Participant participant(options);
    testing::ExchangeOptions exchange;
    if (role == "write") {
      const std::string error = testing::run_writer(participant, exchange, STDIN_FILENO);
      if (!error.empty()) std::fprintf(stderr, "dds_peer: %s\n", error.c_str());
      return error.empty() ? 0 : 1;
    }
    if (role == "read") {
      return testing::run_reader(participant, exchange, STDOUT_FILENO) == "ok" ? 0 : 1;
    }
    std::fprintf(stderr, "dds_peer: --role must be write or read\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_peer: %s\n", e.what());
    return 2;
  }
}

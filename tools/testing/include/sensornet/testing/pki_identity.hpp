#pragma once
// The security options of one node of a `sensornet-pki` deployment: the files of its folder
// OUT/nodes/NAME (docs/security.md), for the tests and their peer processes.

#include <filesystem>
#include <string>

#include "sensornet/dds/backend.hpp"

namespace sensornet::testing {

inline dds::SecurityOptions pki_identity(const std::filesystem::path& pki, const std::string& node,
                                         bool with_crl = false) {
  dds::SecurityOptions s = dds::security_from_folder((pki / "nodes" / node).string());
  if (!with_crl) s.crl.clear();
  return s;
}

}  // namespace sensornet::testing

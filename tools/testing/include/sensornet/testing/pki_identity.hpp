#pragma once
// The security options of one node of a `sensornet-pki` deployment: the files of its folder
// OUT/nodes/NAME (docs/security.md), for the tests and their peer processes.

#include <filesystem>
#include <string>

#include "sensornet/dds/backend.hpp"

namespace sensornet::testing {

inline dds::SecurityOptions pki_identity(const std::filesystem::path& pki, const std::string& node,
                                         bool with_crl = false) {
  const std::filesystem::path d = pki / "nodes" / node;
  return {(d / "identity_ca.pem").string(),
          (d / "cert.pem").string(),
          (d / "key.pem").string(),
          (d / "permissions_ca.pem").string(),
          (d / "governance.p7s").string(),
          (d / "permissions.p7s").string(),
          with_crl ? (d / "identity_ca.crl").string() : std::string()};
}

}  // namespace sensornet::testing

#pragma once
// A `sensornet-pki` deployment made by the tool users run, and the security options of one
// of its nodes (the files of its folder OUT/nodes/NAME, docs/security.md), for the tests,
// their peer processes and the benchmarks.

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sensornet/dds/backend.hpp"
#include "sensornet/dds/topics.hpp"
#include "sensornet/testing/child_process.hpp"

namespace sensornet::testing {

// `pki_tool init` of `deployment_yaml` (written to DIR/deployment.yaml) into DIR/pki, DIR made
// afresh: the PKI's folder. Throws with the tool's output when it fails.
inline std::filesystem::path make_pki(const std::string& pki_tool, const std::filesystem::path& dir,
                                      const std::string& deployment_yaml) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "deployment.yaml") << deployment_yaml;
  ChildProcess pki({pki_tool, "--log-level", "warn", "init", (dir / "deployment.yaml").string(),
                    (dir / "pki").string()},
                   {.stderr_to_stdout = true});
  const std::string out = pki.read_all();
  if (pki.wait() != 0) throw std::runtime_error(pki_tool + " init failed:\n" + out);
  return dir / "pki";
}

inline dds::SecurityOptions pki_identity(const std::filesystem::path& pki, const std::string& node,
                                         bool with_crl = false) {
  dds::SecurityOptions s = dds::security_from_folder((pki / "nodes" / node).string());
  if (!with_crl) s.crl.clear();
  return s;
}

// The scan topic with reliable QoS (its own is best effort, as sensors send it): the
// security tests count what arrives and what is refused, and a datagram lost under load,
// or a first burst a secured Cyclone reader drops before it has the writer's keys, would
// make those counts luck. Permissions and protection are per topic name, whatever the QoS.
inline constexpr Topic<LaserScan> kReliableScan{topics::kSensorScan.name,
                                                dds::QosProfile::kReliableStream};

}  // namespace sensornet::testing

// sensor_node configuration: the shipped files load, and every kind of bad input
// is an error naming the file and the key.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/sensor_node/sensor_node_options.hpp"

namespace sensornet::sensor_node {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    (void)parse_sensor_node_options(yaml, "test.yaml", "/base");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SensorNodeOptions, ShippedConfigsLoad) {
  for (const char* name : {"sensor-sim.yaml", "sensor-hokuyo.yaml", "sensor-log.yaml"}) {
    SCOPED_TRACE(name);
    const auto o = load_sensor_node_options(std::string(SENSORNET_CONFIG_DIR) + "/" + name);
    EXPECT_FALSE(o.node_id.empty());
    EXPECT_DOUBLE_EQ(o.map.range_cutoff, 5.0);
    EXPECT_DOUBLE_EQ(o.publish.map_rate_hz, 1.0);
  }
  const auto sim = load_sensor_node_options(std::string(SENSORNET_CONFIG_DIR) + "/sensor-sim.yaml");
  EXPECT_EQ(sim.source.kind, SourceOptions::Kind::kSim);
  EXPECT_TRUE(std::filesystem::exists(sim.source.sim.world_carmen)) << sim.source.sim.world_carmen;
}

TEST(SensorNodeOptions, DefaultsApplyToAMinimalFile) {
  const auto o = parse_sensor_node_options("node_id: s9\nsource: {type: hokuyo}\n", "t.yaml", "/");
  EXPECT_EQ(o.node_id, "s9");
  EXPECT_EQ(o.source.kind, SourceOptions::Kind::kHokuyo);
  EXPECT_EQ(o.source.hokuyo.device, "/dev/ttyACM0");
  EXPECT_DOUBLE_EQ(o.map.resolution, 0.05);
  EXPECT_DOUBLE_EQ(o.map.range_cutoff, 5.0);
  EXPECT_FALSE(o.initial_guess.has_value());
}

// dds.security.folder: a node's folder from sensornet-pki stands for its six files (and its
// CRL when the folder has one); a file set on its own replaces the folder's.
TEST(SensorNodeOptions, DdsSecurityFolderStandsForTheSixFiles) {
  const std::string head = "node_id: s\nsource: {type: hokuyo}\ndds: {security: {";
  const auto dir = std::filesystem::temp_directory_path() / "sensornet-options-folder";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "identity_ca.crl") << "crl";
  const auto o =
      parse_sensor_node_options(head + "folder: " + dir.string() + "}}\n", "t.yaml", "/");
  dds::SecurityOptions s = app::participant_options(o.dds, "s").security;
  EXPECT_EQ(s.identity_ca, (dir / "identity_ca.pem").string());
  EXPECT_EQ(s.certificate, (dir / "cert.pem").string());
  EXPECT_EQ(s.private_key, (dir / "key.pem").string());
  EXPECT_EQ(s.permissions_ca, (dir / "permissions_ca.pem").string());
  EXPECT_EQ(s.governance, (dir / "governance.p7s").string());
  EXPECT_EQ(s.permissions, (dir / "permissions.p7s").string());
  EXPECT_EQ(s.crl, (dir / "identity_ca.crl").string());
  const auto mixed = parse_sensor_node_options(
      head + "folder: " + dir.string() + ", certificate: /etc/new.pem}}\n", "t.yaml", "/");
  s = app::participant_options(mixed.dds, "s").security;
  EXPECT_EQ(s.certificate, "/etc/new.pem");
  EXPECT_EQ(s.private_key, (dir / "key.pem").string());
  std::filesystem::remove(dir / "identity_ca.crl");
  s = app::participant_options(o.dds, "s").security;
  EXPECT_TRUE(s.crl.empty()) << "no CRL in the folder: none given";
  EXPECT_TRUE(
      app::participant_options(
          parse_sensor_node_options("node_id: s\nsource: {type: hokuyo}\n", "t.yaml", "/").dds, "s")
          .security.certificate.empty());
  std::filesystem::remove_all(dir);
}

TEST(SensorNodeOptions, RelativePathsAreTakenFromTheConfigFilesFolder) {
  const auto o = parse_sensor_node_options(
      "node_id: s1\nsource: {type: carmen, carmen: {file: logs/a.log}}\n", "t.yaml", "/etc/sn");
  EXPECT_EQ(o.source.carmen.file, "/etc/sn/logs/a.log");
}

// The transport keys of the dds: section every node shares (config/dds_section.cpp).
TEST(SensorNodeOptions, DdsTransportKeysAreReadAndCheckedByName) {
  const auto o = parse_sensor_node_options(
      "node_id: s\nsource: {type: hokuyo}\ndds: {max_message_bytes: 1400, "
      "participants_per_host: 210, discovery_server: \"10.0.0.1:11811\", shared_memory: false, "
      "loopback: false, peers: [10.0.0.1], multicast: false}\n",
      "t.yaml", "/");
  EXPECT_EQ(o.dds.max_message_bytes, 1400U);
  EXPECT_EQ(o.dds.participants_per_host, 210);
  EXPECT_EQ(o.dds.discovery_server, "10.0.0.1:11811");
  EXPECT_FALSE(o.dds.shared_memory);
  EXPECT_FALSE(o.dds.multicast);
  EXPECT_FALSE(app::participant_options(o.dds, "s").transport.multicast);
  const auto d = parse_sensor_node_options("node_id: s\nsource: {type: hokuyo}\n", "t.yaml", "/");
  EXPECT_EQ(d.dds.max_message_bytes, 0U) << "0: derived from the path MTU";
  EXPECT_TRUE(d.dds.shared_memory);
  EXPECT_TRUE(d.dds.multicast);
  EXPECT_NE(
      error_of("node_id: s\nsource: {type: hokuyo}\ndds: {loopback: false, multicast: false}\n")
          .find("dds.multicast: is false, but no peers"),
      std::string::npos);
  for (const char* bad : {"max_message_bytes: 100", "max_message_bytes: 70000",
                          "participants_per_host: 0", "discovery_server: nowhere"}) {
    const std::string key = std::string(bad).substr(0, std::string(bad).find(':'));
    EXPECT_NE(error_of(std::string("node_id: s\nsource: {type: hokuyo}\ndds: {") + bad + "}\n")
                  .find("dds." + key),
              std::string::npos)
        << bad;
  }
}

// dds.security: the six files of a node's identity, all or none (docs/security.md).
TEST(SensorNodeOptions, DdsSecurityTakesAllSixFilesOrNone) {
  const std::string head = "node_id: s\nsource: {type: hokuyo}\ndds: {security: {";
  const std::string six =
      "identity_ca: a.pem, certificate: c.pem, private_key: k.pem, permissions_ca: p.pem, "
      "governance: g.p7s, permissions: q.p7s";
  const auto o = parse_sensor_node_options(head + six + "}}\n", "t.yaml", "/");
  EXPECT_EQ(o.dds.security.identity_ca, "a.pem");
  EXPECT_EQ(o.dds.security.private_key, "k.pem");
  EXPECT_EQ(o.dds.security.permissions, "q.p7s");
  const auto off = parse_sensor_node_options("node_id: s\nsource: {type: hokuyo}\n", "t.yaml", "/");
  EXPECT_TRUE(off.dds.security.certificate.empty());
  EXPECT_NE(error_of(head + "identity_ca: a.pem}}\n").find("dds.security.certificate: is required"),
            std::string::npos);
  EXPECT_NE(error_of(head + six + ", password: x}}\n").find("dds.security.password"),
            std::string::npos)
      << "an unknown key is named";
}

TEST(SensorNodeOptions, BadInputNamesTheKey) {
  EXPECT_NE(error_of("source: {type: hokuyo}\n").find("node_id: is required"), std::string::npos);
  EXPECT_NE(error_of("node_id: s\nsource: {type: hokuyo}\nmap: {resolutoin: 0.1}\n")
                .find("map.resolutoin"),
            std::string::npos);
  EXPECT_NE(error_of("node_id: s\nsource: {type: hokuyo}\nmap: {resolution: -0.1}\n")
                .find("map.resolution: must be in"),
            std::string::npos);
  EXPECT_NE(error_of("node_id: s\nsource: {type: laser}\n").find("source.type: must be one of"),
            std::string::npos);
  EXPECT_NE(error_of("node_id: s\nsource: {type: hokuyo}\nmounting: [1, 2]\n")
                .find("mounting: expected [x, y, theta]"),
            std::string::npos);
  EXPECT_NE(error_of("node_id: s\nsource: {type: sim, sim: {pose: [0, 0, 0]}}\n")
                .find("source.sim.world"),
            std::string::npos);
  EXPECT_NE(error_of("node_id: s\nsource: {type: hokuyo}\ndds: {domain: 300}\n").find("dds.domain"),
            std::string::npos);
  EXPECT_NE(error_of("node_id: s\nsource: {type: hokuyo, sim: {scan_interval: 10}}\n")
                .find("source.sim.scan_interval: must be 0..9"),
            std::string::npos);
  EXPECT_NE(error_of("node_id: s\nsource: {type: hokuyo, sim: {scan_interval: -1}}\n")
                .find("source.sim.scan_interval"),
            std::string::npos);
  EXPECT_NE(
      error_of("node_id: s\nsource: {type: hokuyo, sim: {modle: x}}\n").find("source.sim.modle"),
      std::string::npos)
      << "a typo in a section not in use is still caught";
  EXPECT_NE(error_of("node_id: s\nsource: {type: carmen}\n").find("source.carmen.file"),
            std::string::npos);
}

}  // namespace
}  // namespace sensornet::sensor_node

// sensornet-pki (tools/pki), ctest -R pki: the role table, the governance and permissions documents
// and the deployment file's errors as pure functions; then init, check, rotate and revoke with the
// real openssl, and the binary's exit codes.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sensornet/pki/deployment.hpp"
#include "sensornet/pki/documents.hpp"
#include "sensornet/pki/openssl.hpp"
#include "sensornet/pki/pki.hpp"

namespace sensornet::pki {
namespace {

namespace fs = std::filesystem;

using Topics = std::vector<std::string>;

// ---- the role table ----

TEST(pki_roles, EveryRoleHasItsTopics) {
  EXPECT_EQ(role_rules(Role::kSensor).publish,
            (Topics{"sensornet/sensor/scan", "sensornet/sensor/local_map",
                    "sensornet/sensor/motion", "sensornet/status"}));
  EXPECT_TRUE(role_rules(Role::kSensor).subscribe.empty());

  EXPECT_EQ(role_rules(Role::kDriver).publish,
            (Topics{"sensornet/robot/odom", "sensornet/robot/scan", "sensornet/status"}));
  EXPECT_TRUE(role_rules(Role::kDriver).subscribe.empty());

  EXPECT_EQ(role_rules(Role::kRobot).publish,
            (Topics{"sensornet/robot/pose", "sensornet/robot/trajectory", "sensornet/robot/map",
                    "sensornet/robot/graph", "sensornet/robot/submap", "sensornet/status"}));
  EXPECT_EQ(role_rules(Role::kRobot).subscribe,
            (Topics{"sensornet/robot/odom", "sensornet/robot/scan", "sensornet/sensor/local_map",
                    "sensornet/fusion/sensor_pose"}));

  EXPECT_EQ(
      role_rules(Role::kFusion).publish,
      (Topics{"sensornet/fusion/sensor_pose", "sensornet/fusion/global_map", "sensornet/status"}));
  EXPECT_EQ(role_rules(Role::kFusion).subscribe,
            (Topics{"sensornet/sensor/scan", "sensornet/sensor/local_map",
                    "sensornet/sensor/motion", "sensornet/robot/map", "sensornet/robot/graph",
                    "sensornet/robot/submap", "sensornet/status"}));

  EXPECT_TRUE(role_rules(Role::kRecorder).publish.empty());
  EXPECT_EQ(role_rules(Role::kRecorder).subscribe, (Topics{"*"}));
  EXPECT_EQ(role_rules(Role::kReplayer).publish, (Topics{"sensornet/*"}));
  EXPECT_TRUE(role_rules(Role::kReplayer).subscribe.empty());
  EXPECT_TRUE(role_rules(Role::kBridge).publish.empty());
  EXPECT_EQ(role_rules(Role::kBridge).subscribe, (Topics{"sensornet/*"}));
  EXPECT_EQ(role_rules(Role::kRos2).publish, (Topics{"rt/*"}));
  EXPECT_EQ(role_rules(Role::kRos2).subscribe, (Topics{"sensornet/*"}));
  EXPECT_EQ(role_rules(Role::kBench).publish, (Topics{"sensornet/bench/*"}));
  EXPECT_EQ(role_rules(Role::kBench).subscribe, (Topics{"sensornet/bench/*"}));
}

TEST(pki_roles, NamesRoundTrip) {
  ASSERT_EQ(all_roles().size(), 9u);
  for (const Role role : all_roles()) EXPECT_EQ(parse_role(to_string(role)), role);
  EXPECT_FALSE(parse_role("Sensor"));
  EXPECT_FALSE(parse_role(""));
}

// ---- the documents ----

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The position of each of `elements` in `xml`, checking they come in this order.
void expect_in_order(const std::string& xml, const std::vector<std::string>& elements) {
  std::size_t at = 0;
  for (const auto& e : elements) {
    auto found = xml.find("<" + e, at);  // the element, with or without attributes
    while (found != std::string::npos && xml[found + 1 + e.size()] != '>' &&
           xml[found + 1 + e.size()] != ' ')
      found = xml.find("<" + e, found + 1);
    ASSERT_NE(found, std::string::npos) << "<" << e << "> missing or out of order";
    at = found;
  }
}

TEST(pki_governance, EncryptProtectsEverythingButRtps) {
  const auto xml = governance_xml({0}, Protection::kEncrypt);
  EXPECT_EQ(element_text(xml, "allow_unauthenticated_participants"), "false");
  EXPECT_EQ(element_text(xml, "enable_join_access_control"), "true");
  EXPECT_EQ(element_text(xml, "discovery_protection_kind"), "ENCRYPT");
  EXPECT_EQ(element_text(xml, "liveliness_protection_kind"), "ENCRYPT");
  EXPECT_EQ(element_text(xml, "rtps_protection_kind"), "NONE");
  EXPECT_EQ(element_text(xml, "topic_expression"), "*");
  EXPECT_EQ(element_text(xml, "enable_discovery_protection"), "true");
  EXPECT_EQ(element_text(xml, "enable_liveliness_protection"), "true");
  EXPECT_EQ(element_text(xml, "enable_read_access_control"), "true");
  EXPECT_EQ(element_text(xml, "enable_write_access_control"), "true");
  EXPECT_EQ(element_text(xml, "metadata_protection_kind"), "ENCRYPT");
  EXPECT_EQ(element_text(xml, "data_protection_kind"), "ENCRYPT");
  EXPECT_EQ(element_text(xml, "domains"), "\n        <id>0</id>\n      ");
  EXPECT_EQ(count(xml, "<domain_rule>"), 1);
  EXPECT_EQ(count(xml, "<topic_rule>"), 1);
  EXPECT_EQ(count(xml, "<!--"), 0);  // no comments: Fast DDS walks sibling nodes
  // Fast DDS 2.9's GovernanceParser order.
  expect_in_order(
      xml,
      {"dds", "domain_access_rules", "domain_rule", "domains", "allow_unauthenticated_participants",
       "enable_join_access_control", "discovery_protection_kind", "liveliness_protection_kind",
       "rtps_protection_kind", "topic_access_rules", "topic_rule", "topic_expression",
       "enable_discovery_protection", "enable_liveliness_protection", "enable_read_access_control",
       "enable_write_access_control", "metadata_protection_kind", "data_protection_kind"});
}

TEST(pki_governance, SignAndNone) {
  const auto sign = governance_xml({0}, Protection::kSign);
  for (const char* e : {"discovery_protection_kind", "liveliness_protection_kind",
                        "metadata_protection_kind", "data_protection_kind"})
    EXPECT_EQ(element_text(sign, e), "SIGN") << e;
  EXPECT_EQ(element_text(sign, "rtps_protection_kind"), "NONE");
  EXPECT_EQ(count(sign, "ENCRYPT"), 0);

  const auto none = governance_xml({0}, Protection::kNone);
  for (const char* e : {"discovery_protection_kind", "liveliness_protection_kind",
                        "rtps_protection_kind", "metadata_protection_kind", "data_protection_kind"})
    EXPECT_EQ(element_text(none, e), "NONE") << e;
  // Authentication and access control stay on.
  EXPECT_EQ(element_text(none, "allow_unauthenticated_participants"), "false");
  EXPECT_EQ(element_text(none, "enable_join_access_control"), "true");
  EXPECT_EQ(element_text(none, "enable_read_access_control"), "true");
}

TEST(pki_governance, EveryDomainIsListed) {
  const auto xml = governance_xml({0, 7, 42}, Protection::kEncrypt);
  EXPECT_NE(xml.find("<id>0</id>\n        <id>7</id>\n        <id>42</id>"), std::string::npos);
}

Validity fixed_validity() {
  using namespace std::chrono;
  // 2030-01-02T03:04:05Z and a year later.
  const auto t = system_clock::time_point(seconds(1893553445));
  return {t, t + hours(24 * 365)};
}

TEST(pki_permissions, SubjectTopicsAndDefaultDeny) {
  const auto xml = permissions_xml("robot", role_rules(Role::kRobot), {0}, fixed_validity());
  EXPECT_NE(xml.find("<grant name=\"robot_grant\">"), std::string::npos);
  EXPECT_EQ(element_text(xml, "subject_name"), "CN=robot,O=sensornet");
  EXPECT_EQ(element_text(xml, "not_before"), "2030-01-02T03:04:05");
  EXPECT_EQ(element_text(xml, "not_after"), "2031-01-02T03:04:05");
  EXPECT_EQ(element_text(xml, "default"), "DENY");
  EXPECT_NE(xml.find("xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/"
                     "20170901/omg_shared_ca_permissions.xsd\""),
            std::string::npos);
  const auto publish = element_text(xml, "publish");
  const auto subscribe = element_text(xml, "subscribe");
  for (const auto& t : role_rules(Role::kRobot).publish)
    EXPECT_NE(publish.find("<topic>" + t + "</topic>"), std::string::npos) << t;
  for (const auto& t : role_rules(Role::kRobot).subscribe)
    EXPECT_NE(subscribe.find("<topic>" + t + "</topic>"), std::string::npos) << t;
  EXPECT_EQ(count(publish, "<topic>"), 6);
  EXPECT_EQ(count(subscribe, "<topic>"), 4);
  EXPECT_EQ(count(xml, "<allow_rule>"), 1);
  EXPECT_EQ(count(xml, "<deny_rule>"), 0);
  // Fast DDS 2.9's PermissionsParser order: default last, domains first in the rule.
  expect_in_order(
      xml, {"dds", "permissions", "grant", "subject_name", "validity", "not_before", "not_after",
            "allow_rule", "domains", "id", "publish", "subscribe", "default"});
}

TEST(pki_permissions, NoEmptyPublishOrSubscribe) {
  const auto sensor = permissions_xml("s1", role_rules(Role::kSensor), {0}, fixed_validity());
  EXPECT_EQ(count(sensor, "<publish>"), 1);
  EXPECT_EQ(count(sensor, "<subscribe>"), 0);
  const auto recorder = permissions_xml("rec", role_rules(Role::kRecorder), {3}, fixed_validity());
  EXPECT_EQ(count(recorder, "<publish>"), 0);
  EXPECT_EQ(count(recorder, "<subscribe>"), 1);
  EXPECT_NE(recorder.find("<topic>*</topic>"), std::string::npos);
  EXPECT_NE(recorder.find("<id>3</id>"), std::string::npos);
}

TEST(pki_permissions, RevokedAllowsNothing) {
  const auto xml = revoked_permissions_xml("robot", fixed_validity());
  EXPECT_EQ(element_text(xml, "subject_name"), "CN=robot,O=sensornet");
  EXPECT_EQ(element_text(xml, "default"), "DENY");
  EXPECT_EQ(count(xml, "_rule>"), 0);
}

TEST(pki_permissions, ValidityStartsADayBackForFastDdsLocalTime) {
  const auto v = validity_from_now(30);
  const auto now = std::chrono::system_clock::now();
  EXPECT_LT(v.not_before, now - std::chrono::hours(23));
  EXPECT_GT(v.not_after, now + std::chrono::hours(24 * 30 - 1));
}

// ---- the deployment file ----

constexpr const char* kThreeNodes = R"(deployment: demo
domain: 0
protection: encrypt
validity_days: 365
nodes:
  - {name: s-corridor, role: sensor}
  - {name: robot, role: robot}
  - {name: fusion, role: fusion}
)";

// The DeploymentError message of parsing `yaml` ("" when it parses).
std::string error_of(const std::string& yaml) {
  try {
    parse_deployment(yaml, "deploy.yaml");
  } catch (const DeploymentError& e) {
    return e.what();
  }
  return "";
}

TEST(pki_deployment, ParsesAndRoundTrips) {
  const auto d = parse_deployment(kThreeNodes, "deploy.yaml");
  EXPECT_EQ(d.name, "demo");
  EXPECT_EQ(d.domains, (std::vector<uint32_t>{0}));
  EXPECT_EQ(d.protection, Protection::kEncrypt);
  EXPECT_EQ(d.validity_days, 365);
  ASSERT_EQ(d.nodes.size(), 3u);
  EXPECT_EQ(d.nodes[1].name, "robot");
  EXPECT_EQ(d.nodes[1].role, Role::kRobot);

  const auto again = parse_deployment(deployment_yaml(d), "again");
  EXPECT_EQ(again.name, d.name);
  EXPECT_EQ(again.domains, d.domains);
  EXPECT_EQ(again.nodes.size(), 3u);
  EXPECT_EQ(again.nodes[2].role, Role::kFusion);

  // Names YAML would read as something else are quoted when written.
  Deployment odd = d;
  odd.nodes = {{"null", Role::kSensor}, {"true", Role::kBridge}, {"1e3", Role::kRos2}};
  const auto odd_again = parse_deployment(deployment_yaml(odd), "odd");
  ASSERT_EQ(odd_again.nodes.size(), 3u);
  EXPECT_EQ(odd_again.nodes[0].name, "null");
  EXPECT_EQ(odd_again.nodes[1].name, "true");
  EXPECT_EQ(odd_again.nodes[2].name, "1e3");

  const auto list = parse_deployment(
      "deployment: x\ndomain: [1, 2]\nprotection: none\nnodes: [{name: a, role: ros2}]\n", "f");
  EXPECT_EQ(list.domains, (std::vector<uint32_t>{1, 2}));
  EXPECT_EQ(list.protection, Protection::kNone);
}

TEST(pki_deployment, ErrorsNameTheFileKeyAndNode) {
  auto e = error_of(std::string(kThreeNodes) + "colour: blue\n");
  EXPECT_NE(e.find("deploy.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'colour'"), std::string::npos) << e;

  e = error_of("deployment: d\nnodes:\n  - {name: a, role: sensor, x: 1}\n");
  EXPECT_NE(e.find("nodes[0] 'a'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'x'"), std::string::npos) << e;

  e = error_of("deployment: d\nnodes:\n  - {name: a, role: sensor}\n  - {name: b, role: sensr}\n");
  EXPECT_NE(e.find("deploy.yaml: nodes[1] 'b'.role: unknown role 'sensr'"), std::string::npos) << e;

  e = error_of("deployment: d\nnodes:\n  - {name: a, role: sensor}\n  - {name: a, role: robot}\n");
  EXPECT_NE(e.find("nodes[1] 'a'"), std::string::npos) << e;
  EXPECT_NE(e.find("used twice"), std::string::npos) << e;

  e = error_of("deployment: d\nnodes:\n  - {name: 'a b', role: sensor}\n");
  EXPECT_NE(e.find("nodes[0].name: 'a b'"), std::string::npos) << e;
  e = error_of("deployment: d\nnodes:\n  - {name: '', role: sensor}\n");
  EXPECT_NE(e.find("nodes[0].name"), std::string::npos) << e;

  e = error_of("deployment: d\ndomain: 231\nnodes: [{name: a, role: sensor}]\n");
  EXPECT_NE(e.find("domain: 231 is out of range [0, 230]"), std::string::npos) << e;
  e = error_of("deployment: d\ndomain: [1, 1]\nnodes: [{name: a, role: sensor}]\n");
  EXPECT_NE(e.find("domain[1]"), std::string::npos) << e;
  e = error_of("deployment: d\nvalidity_days: 0\nnodes: [{name: a, role: sensor}]\n");
  EXPECT_NE(e.find("validity_days: 0 is out of range"), std::string::npos) << e;
  e = error_of("deployment: d\nprotection: strong\nnodes: [{name: a, role: sensor}]\n");
  EXPECT_NE(e.find("protection: 'strong'"), std::string::npos) << e;
  e = error_of("deployment: d/e\nnodes: [{name: a, role: sensor}]\n");
  EXPECT_NE(e.find("deployment: 'd/e'"), std::string::npos) << e;
  e = error_of("deployment: d\nnodes: []\n");
  EXPECT_NE(e.find("nodes: expected a non-empty list"), std::string::npos) << e;
  e = error_of("nodes: [{name: a, role: sensor}]\n");
  EXPECT_NE(e.find("deployment: is required"), std::string::npos) << e;
  e = error_of("deployment: [d\n");
  EXPECT_NE(e.find("deploy.yaml: line"), std::string::npos) << e;
}

// ---- with the real openssl ----

// A folder of its own under the temporary directory (tests run in parallel), removed after.
class PkiFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("sensornet-pki-" + std::string(info->name()) + "-" +
                                     std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    out_ = dir_ / "pki";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  static std::string read(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }
  static void write(const fs::path& file, const std::string& text) {
    std::ofstream(file, std::ios::binary) << text;
  }
  static ProcessResult openssl(const std::vector<std::string>& args) {
    std::vector<std::string> argv{"openssl"};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_process(argv);
  }
  static std::string serial(const fs::path& cert) {
    return openssl({"x509", "-in", cert.string(), "-noout", "-serial"}).out;
  }
  static std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
  }
  // Runs the binary; its exit code, output in `output`.
  int binary(const std::vector<std::string>& args, std::string* output = nullptr) const {
    std::vector<std::string> argv{SENSORNET_PKI};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = run_process(argv);
    if (output != nullptr) *output = r.out + r.err;
    return r.status;
  }

  fs::path dir_, out_;
};
// ctest names start with the suite: lowercase, so that `ctest -R pki` selects them all.
using pki_openssl = PkiFiles;

TEST_F(pki_openssl, InitWritesWhatBothVendorsVerify) {
  const auto d = parse_deployment(kThreeNodes, "deploy.yaml");
  const auto summary = joined(init(d, out_));
  EXPECT_NE(summary.find("CN=robot,O=sensornet"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("PRIVATE KEY"), std::string::npos) << summary;

  const fs::path robot = out_ / "nodes" / "robot";
  for (const char* f :
       {"key.pem", "cert.pem", "permissions.xml", "permissions.p7s", "identity_ca.pem",
        "permissions_ca.pem", "governance.p7s", "identity_ca.crl"})
    EXPECT_TRUE(fs::exists(robot / f)) << f;
  for (const char* f : {"ca/identity_ca.key", "ca/identity_ca.pem", "ca/permissions_ca.key",
                        "ca/permissions_ca.pem", "governance.xml", "governance.p7s"})
    EXPECT_TRUE(fs::exists(out_ / f)) << f;

  const auto verify = openssl(
      {"verify", "-CAfile", (out_ / "ca/identity_ca.pem").string(), (robot / "cert.pem").string()});
  EXPECT_EQ(verify.status, 0) << verify.out << verify.err;
  const auto smime = openssl({"smime", "-verify", "-in", (robot / "permissions.p7s").string(),
                              "-CAfile", (robot / "permissions_ca.pem").string(), "-text"});
  EXPECT_EQ(smime.status, 0) << smime.err;
  EXPECT_NE(smime.out.find("<subject_name>CN=robot,O=sensornet</subject_name>"), std::string::npos);

  // The subject_name is the certificate's subject exactly as the vendors print it.
  const auto subject = openssl(
      {"x509", "-in", (robot / "cert.pem").string(), "-noout", "-subject", "-nameopt", "RFC2253"});
  EXPECT_EQ(subject.out,
            "subject=" + element_text(read(robot / "permissions.xml"), "subject_name") + "\n");

  struct stat st {};
  ASSERT_EQ(::stat((robot / "key.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777U, 0600U);
  ASSERT_EQ(::stat((out_ / "ca/identity_ca.key").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777U, 0600U);

  // Serials are unique in the deployment.
  EXPECT_NE(serial(robot / "cert.pem"), serial(out_ / "nodes/fusion/cert.pem"));
  EXPECT_NE(serial(robot / "cert.pem"), serial(out_ / "nodes/s-corridor/cert.pem"));

  const auto ok = check(out_, std::nullopt);
  EXPECT_TRUE(ok.ok()) << joined(ok.problems);
  EXPECT_EQ(ok.checked.size(), 4u) << joined(ok.checked);  // governance + 3 nodes

  // A second init is refused; --force replaces.
  EXPECT_THROW(init(d, out_), UsageError);
  PkiOptions force;
  force.force = true;
  EXPECT_NO_THROW(init(d, out_, force));
  EXPECT_TRUE(check(out_, std::nullopt).ok());
}

TEST_F(pki_openssl, CheckNamesATamperedFileAndABadKeyMode) {
  init(parse_deployment(kThreeNodes, "deploy.yaml"), out_);
  const fs::path p7s = out_ / "nodes/fusion/permissions.p7s";
  std::string text = read(p7s);
  const auto at = text.find("sensornet/robot/map");
  ASSERT_NE(at, std::string::npos);
  text[at + 10] = 'X';  // inside the signed content
  write(p7s, text);
  fs::permissions(out_ / "nodes/robot/key.pem", fs::perms::group_read, fs::perm_options::add);

  const auto r = check(out_, std::nullopt);
  ASSERT_FALSE(r.ok());
  const auto problems = joined(r.problems);
  EXPECT_NE(problems.find("nodes/fusion/permissions.p7s: does not verify"), std::string::npos)
      << problems;
  EXPECT_NE(problems.find("nodes/robot/key.pem: mode is 0640"), std::string::npos) << problems;
  EXPECT_EQ(problems.find("s-corridor"), std::string::npos) << problems;
  EXPECT_TRUE(check(out_, std::string("s-corridor")).ok());
}

TEST_F(pki_openssl, RotateGivesANewSerialAndKeepsTheOldCertificate) {
  init(parse_deployment(kThreeNodes, "deploy.yaml"), out_);
  const fs::path robot = out_ / "nodes/robot";
  const auto old_serial = serial(robot / "cert.pem");
  const auto old_key = read(robot / "key.pem");
  rotate(out_, "robot");
  EXPECT_NE(serial(robot / "cert.pem"), old_serial);
  EXPECT_EQ(serial(robot / "cert.pem.old"), old_serial);
  EXPECT_NE(read(robot / "key.pem"), old_key);
  const auto verify = openssl({"verify", "-CAfile", (out_ / "ca/identity_ca.pem").string(),
                               (robot / "cert.pem.old").string()});
  EXPECT_EQ(verify.status, 0) << verify.out << verify.err;
  const auto r = check(out_, std::nullopt);
  EXPECT_TRUE(r.ok()) << joined(r.problems);
  EXPECT_THROW(rotate(out_, "nobody"), UsageError);
}

TEST_F(pki_openssl, RevokeLeavesADenyOnlyNodeOnTheCrl) {
  init(parse_deployment(kThreeNodes, "deploy.yaml"), out_);
  const fs::path robot = out_ / "nodes/robot";
  const auto summary = joined(revoke(out_, "robot"));
  EXPECT_NE(summary.find("must get the new files"), std::string::npos) << summary;

  EXPECT_FALSE(fs::exists(robot / "key.pem"));
  const auto xml = read(robot / "permissions.xml");
  EXPECT_EQ(xml.find("allow_rule"), std::string::npos) << xml;
  EXPECT_EQ(element_text(xml, "default"), "DENY");
  const auto smime =
      openssl({"smime", "-verify", "-text", "-in", (robot / "permissions.p7s").string(), "-CAfile",
               (out_ / "ca/permissions_ca.pem").string()});
  EXPECT_EQ(smime.status, 0) << smime.err;
  EXPECT_EQ(smime.out.find("allow_rule"), std::string::npos);
  EXPECT_EQ(revoked_names(out_), (std::vector<std::string>{"robot"}));
  EXPECT_NE(read(out_ / "revoked.txt").find("CN=robot,O=sensornet"), std::string::npos);

  // The certificate is on the CRL (copied to the other nodes), the others are not.
  const auto crl = (out_ / "nodes/fusion/identity_ca.crl").string();
  const auto ca = (out_ / "ca/identity_ca.pem").string();
  EXPECT_NE(openssl({"verify", "-CAfile", ca, "-crl_check", "-CRLfile", crl,
                     (robot / "cert.pem").string()})
                .status,
            0);
  EXPECT_EQ(openssl({"verify", "-CAfile", ca, "-crl_check", "-CRLfile", crl,
                     (out_ / "nodes/fusion/cert.pem").string()})
                .status,
            0);
  const auto r = check(out_, std::nullopt);
  EXPECT_TRUE(r.ok()) << joined(r.problems);
  EXPECT_THROW(rotate(out_, "robot"), UsageError);
  EXPECT_THROW(revoke(out_, "robot"), UsageError);
}

TEST_F(pki_openssl, AddMakesOnlyTheNewNodes) {
  const auto d = parse_deployment(kThreeNodes, "deploy.yaml");
  init(d, out_);
  const auto robot_cert = read(out_ / "nodes/robot/cert.pem");
  const auto governance = read(out_ / "governance.p7s");
  auto more = d;
  more.nodes.push_back({"bridge", Role::kBridge});
  const auto summary = joined(add(more, out_));
  EXPECT_NE(summary.find("bridge"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(out_ / "nodes/bridge/key.pem"));
  EXPECT_EQ(read(out_ / "nodes/robot/cert.pem"), robot_cert);
  EXPECT_EQ(read(out_ / "governance.p7s"), governance);
  EXPECT_TRUE(check(out_, std::nullopt).ok());
  EXPECT_NE(joined(add(more, out_)).find("nothing written"), std::string::npos);

  auto changed = more;
  changed.nodes[1].role = Role::kFusion;
  EXPECT_THROW(add(changed, out_), UsageError);
  auto other_domain = more;
  other_domain.domains = {5};
  EXPECT_THROW(add(other_domain, out_), UsageError);
}

TEST_F(pki_openssl, TheBinaryExitCodes) {
  const fs::path yaml = dir_ / "deploy.yaml";
  write(yaml, kThreeNodes);
  std::string output;
  EXPECT_EQ(binary({"init", yaml.string(), out_.string()}, &output), 0) << output;
  EXPECT_NE(output.find("CN=fusion,O=sensornet"), std::string::npos) << output;
  EXPECT_EQ(binary({"init", yaml.string(), out_.string()}, &output), 2) << output;
  EXPECT_NE(output.find("--force"), std::string::npos) << output;
  EXPECT_EQ(binary({"check", out_.string()}, &output), 0) << output;

  std::string text = read(out_ / "nodes/s-corridor/permissions.p7s");
  const auto at = text.find("<default>DENY");
  ASSERT_NE(at, std::string::npos);
  text[at + 10] = 'Y';
  write(out_ / "nodes/s-corridor/permissions.p7s", text);
  EXPECT_EQ(binary({"check", out_.string()}, &output), 1) << output;
  EXPECT_NE(output.find("nodes/s-corridor/permissions.p7s"), std::string::npos) << output;

  const fs::path bad = dir_ / "bad.yaml";
  write(bad, "deployment: d\nnodes:\n  - {name: a, role: pilot}\n");
  EXPECT_EQ(binary({"init", bad.string(), (dir_ / "other").string()}, &output), 2) << output;
  EXPECT_NE(output.find("bad.yaml: nodes[0] 'a'.role: unknown role 'pilot'"), std::string::npos)
      << output;
  EXPECT_EQ(binary({"rotate", out_.string(), "nobody"}, &output), 2) << output;
  EXPECT_EQ(
      binary({"--openssl", "/nonexistent/openssl", "rotate", out_.string(), "robot"}, &output), 1)
      << output;
  EXPECT_NE(output.find("cannot run '/nonexistent/openssl'"), std::string::npos) << output;
  EXPECT_NE(binary({"frobnicate"}, &output), 0);
}

}  // namespace
}  // namespace sensornet::pki

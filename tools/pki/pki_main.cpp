// sensornet-pki: the keys, certificates and signed documents of DDS Security 1.1 (builtin
// PKI-DH, Access-Permissions, AES-GCM-GMAC plugins) for a deployment, for Fast DDS 2.9 and
// Cyclone DDS 0.10 alike, made with the openssl command-line tool.
//   sensornet-pki init deploy.yaml out/pki        both CAs, governance, every node
//   sensornet-pki add deploy.yaml out/pki         only the nodes new in the file
//   sensornet-pki rotate out/pki robot            a new key and certificate for one node
//   sensornet-pki revoke out/pki robot            CRL, DENY-only permissions, key deleted
//   sensornet-pki check out/pki [robot]           verify everything; exit 1 on a problem
// Exit codes: 0 done, 1 a check found problems or openssl / a file operation failed, 2 a bad
// deployment file or command line, or a request that cannot be done (e.g. init over a PKI).
//
// A limit of the vendors, not of these files: Debian's Fast DDS 2.9.1 always proposes
// DH+MODP-2048-256 when it starts a PKI-DH handshake and sends the DH public key as raw
// bytes, which Cyclone 0.10 (an ASN.1 INTEGER) cannot read ("Begin handshake reply failed:
// Failed to convert octet sequence to ASN1 integer"; Fast DDS issue #3802, Cyclone #701,
// #1547). The participant with the lower GUID starts, and PKI-DH takes the GUID prefix from
// SHA-256 of the certificate's subject: a Fast DDS node and a Cyclone node authenticate
// only when the Cyclone node's subject hashes lower. Same-vendor pairs are not affected.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "sensornet/app/logging.hpp"
#include "sensornet/pki/deployment.hpp"
#include "sensornet/pki/pki.hpp"
#include "sensornet/version.hpp"

namespace {

constexpr int kFailed = 1;
constexpr int kBadInput = 2;

void print(const sensornet::pki::Summary& lines) {
  for (const auto& line : lines) std::printf("%s\n", line.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sensornet;
  CLI::App cli{
      "sensornet-pki: the DDS Security files of a deployment (identity and permissions CAs, a "
      "key, certificate and signed permissions per node, signed governance) for Fast DDS and "
      "Cyclone DDS, made with the openssl tool",
      "sensornet-pki"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  cli.require_subcommand(1);
  std::string log_level = "info";
  pki::PkiOptions options;
  cli.add_option("--log-level", log_level,
                 "trace, debug (every openssl command), info, warn, error")
      ->capture_default_str();
  cli.add_option("--openssl", options.openssl, "the openssl program")->capture_default_str();

  std::string deployment_file, out_dir, name;
  auto* init = cli.add_subcommand(
      "init", "make both CAs, the governance document and every node's files in OUT_DIR");
  init->add_option("DEPLOYMENT", deployment_file, "deployment YAML")->required();
  init->add_option("OUT_DIR", out_dir, "output folder")->required();
  init->add_flag("--force", options.force,
                 "replace an existing PKI in OUT_DIR (everything it issued becomes useless)");

  auto* add = cli.add_subcommand(
      "add", "make the files of the nodes new in DEPLOYMENT; nothing else is signed again");
  add->add_option("DEPLOYMENT", deployment_file, "deployment YAML")->required();
  add->add_option("OUT_DIR", out_dir, "a folder made by init")->required();

  auto* rotate = cli.add_subcommand(
      "rotate",
      "a new key and certificate for NAME, its permissions signed again (the old "
      "certificate kept as cert.pem.old)");
  rotate->add_option("OUT_DIR", out_dir, "a folder made by init")->required();
  rotate->add_option("NAME", name, "the node")->required();

  auto* revoke = cli.add_subcommand(
      "revoke",
      "put NAME's certificates on the CRL, delete its key, replace its permissions "
      "by a DENY-only document and list it in revoked.txt");
  revoke->add_option("OUT_DIR", out_dir, "a folder made by init")->required();
  revoke->add_option("NAME", name, "the node")->required();

  auto* check = cli.add_subcommand(
      "check",
      "verify certificates, keys (mode 0600, matching) and signed documents; exit 1 "
      "naming every file with a problem");
  check->add_option("OUT_DIR", out_dir, "a folder made by init")->required();
  check->add_option("NAME", name, "only this node");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    return rc == 0 ? 0 : kBadInput;
  }
  try {
    sensornet::app::setup_logging("sensornet-pki", log_level);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  }

  try {
    if (*init) {
      print(pki::init(pki::load_deployment(deployment_file), out_dir, options));
    } else if (*add) {
      print(pki::add(pki::load_deployment(deployment_file), out_dir, options));
    } else if (*rotate) {
      print(pki::rotate(out_dir, name, options));
    } else if (*revoke) {
      print(pki::revoke(out_dir, name, options));
    } else if (*check) {
      const auto result =
          pki::check(out_dir, name.empty() ? std::nullopt : std::optional(name), options);
      print(result.checked);
      for (const auto& problem : result.problems) std::printf("PROBLEM %s\n", problem.c_str());
      std::printf("sensornet-pki check: %zu problem(s)\n", result.problems.size());
      return result.ok() ? 0 : kFailed;
    }
    return 0;
  } catch (const pki::DeploymentError& e) {
    spdlog::error("{}", e.what());
    return kBadInput;
  } catch (const pki::UsageError& e) {
    spdlog::error("{}", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kFailed;
  }
}

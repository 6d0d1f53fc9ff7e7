#pragma once
// sensornet-pki's commands over an output folder (docs: `sensornet-pki --help`):
//
//   OUT_DIR/deployment.yaml          the deployment as issued (rotate, revoke, check read it)
//   OUT_DIR/governance.xml, .p7s     the governance document, signed by the permissions CA
//   OUT_DIR/revoked.txt              the revoked nodes (after a revoke)
//   OUT_DIR/ca/                      both CAs (keys 0600) and the identity CA's `openssl ca`
//                                    database: openssl.cnf, index.txt, serial, issued/,
//                                    identity_ca.crl (the CRL, from the start)
//   OUT_DIR/nodes/<name>/            all one device needs: key.pem (0600), cert.pem,
//                                    permissions.xml, permissions.p7s and copies of
//                                    identity_ca.pem, permissions_ca.pem, governance.p7s,
//                                    identity_ca.crl
//
// Errors: UsageError and DeploymentError (exit 2: what the user asked for cannot be done),
// OpensslError and std::runtime_error (exit 1: a failed openssl or file operation).

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensornet/pki/deployment.hpp"

namespace sensornet::pki {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PkiOptions {
  std::string openssl = "openssl";  // the openssl program (PATH is searched)
  bool force = false;               // init: replace an existing OUT_DIR/ca and everything issued
};

// What a command did, one line each, for the user (paths, names, serials; never key
// material).
using Summary = std::vector<std::string>;

// Both CAs, the governance document and every node. Refuses (UsageError) when OUT_DIR/ca
// exists, unless options.force.
Summary init(const Deployment& deployment, const std::filesystem::path& out_dir,
             const PkiOptions& options = {});

// What is missing for nodes new in `deployment` (not in OUT_DIR/deployment.yaml); nothing
// else is touched or re-signed. A changed deployment name, domain or protection, or a node
// whose role changed, is a UsageError (they would need everything re-signed: init --force).
Summary add(const Deployment& deployment, const std::filesystem::path& out_dir,
            const PkiOptions& options = {});

// A new key and certificate (new serial) for one node, its permissions signed again with
// a validity from now; the previous certificate stays as cert.pem.old until the next rotate.
Summary rotate(const std::filesystem::path& out_dir, const std::string& name,
               const PkiOptions& options = {});

// Revokes every certificate issued to the node (the CRL OUT_DIR/ca/identity_ca.crl and its
// copies in every node folder), deletes its key, replaces its permissions by a signed
// DENY-only document and lists it in OUT_DIR/revoked.txt.
Summary revoke(const std::filesystem::path& out_dir, const std::string& name,
               const PkiOptions& options = {});

struct CheckResult {
  Summary checked;                    // what was checked and found fine
  std::vector<std::string> problems;  // "FILE: what is wrong"
  bool ok() const { return problems.empty(); }
};

// Verifies the CAs, the governance document and each node (or only `name`): certificate
// against the identity CA and its CRL, subject, key mode 0600, key matches certificate,
// signed documents against the permissions CA and equal to their .xml, copies equal to
// the originals.
CheckResult check(const std::filesystem::path& out_dir, const std::optional<std::string>& name,
                  const PkiOptions& options = {});

// The lines of OUT_DIR/revoked.txt: the names revoked.
std::vector<std::string> revoked_names(const std::filesystem::path& out_dir);

}  // namespace sensornet::pki

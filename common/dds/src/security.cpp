#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include "sensornet/dds/backend.hpp"
#include "sensornet/dds/error.hpp"

namespace sensornet::dds {
namespace {

// What the first bytes of each file must hold; the vendors would refuse a wrong file with a
// handshake error that names neither the file nor the option.
struct Expected {
  const char* option;
  const std::string* path;
  const char* marker;
  const char* what;
};

void check(const Expected& f) {
  const std::string where = std::string("dds.security.") + f.option;
  if (f.path->empty())
    throw DdsError(where + " is not set: security needs all six files (docs/security.md)");
  std::ifstream in(*f.path, std::ios::binary);
  if (!in) throw DdsError(where + ": cannot read '" + *f.path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find(f.marker) == std::string::npos)
    throw DdsError(where + ": '" + *f.path + "' is not " + f.what);
}

}  // namespace

void check_security_files(const SecurityOptions& s) {
  if (!s.enabled()) return;
  const Expected files[] = {
      {"identity_ca", &s.identity_ca, "-----BEGIN CERTIFICATE-----", "a PEM certificate"},
      {"certificate", &s.certificate, "-----BEGIN CERTIFICATE-----", "a PEM certificate"},
      {"private_key", &s.private_key, "PRIVATE KEY-----", "a PEM private key"},
      {"permissions_ca", &s.permissions_ca, "-----BEGIN CERTIFICATE-----", "a PEM certificate"},
      {"governance", &s.governance, "multipart/signed", "an S/MIME signed document"},
      {"permissions", &s.permissions, "multipart/signed", "an S/MIME signed document"},
  };
  if (!s.crl.empty()) {
    const Expected crl{"crl", &s.crl, "-----BEGIN X509 CRL-----", "a PEM revocation list"};
    check(crl);
  }
  for (const auto& f : files) check(f);
}

SecurityOptions security_from_folder(const std::string& folder) {
  const std::filesystem::path d(folder);
  const auto at = [&d](const char* name) { return (d / name).string(); };
  SecurityOptions s{at("identity_ca.pem"),
                    at("cert.pem"),
                    at("key.pem"),
                    at("permissions_ca.pem"),
                    at("governance.p7s"),
                    at("permissions.p7s"),
                    ""};
  if (std::filesystem::exists(d / "identity_ca.crl")) s.crl = at("identity_ca.crl");
  return s;
}

}  // namespace sensornet::dds

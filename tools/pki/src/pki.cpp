#include "sensornet/pki/pki.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include "sensornet/pki/documents.hpp"
#include "sensornet/pki/openssl.hpp"

namespace sensornet::pki {
namespace {

namespace fs = std::filesystem;

// The identity CA's `openssl ca` configuration (run in OUT_DIR/ca), and the `openssl req`
// sections of both CAs. `preserve = yes` keeps the request's RDN order (O, then CN): the
// subject prints in RFC 2253 as "CN=<name>,O=sensornet" (documents.hpp, subject_name()).
// The permissions CA signs the S/MIME documents itself, so it needs digitalSignature:
// PKCS7_verify() over a trust store (`openssl smime -verify`, and the vendors' verification
// of governance and permissions) checks the signer for the "smime_sign" purpose, which
// refuses a key usage without it ("unsuitable certificate purpose").
constexpr const char* kOpensslCnf =
    R"(# sensornet-pki: the identity CA's openssl ca database (run in this folder).
[ ca ]
default_ca = identity_ca

[ identity_ca ]
dir = .
database = $dir/index.txt
new_certs_dir = $dir/issued
serial = $dir/serial
crlnumber = $dir/crlnumber
certificate = $dir/identity_ca.pem
private_key = $dir/identity_ca.key
default_md = sha256
default_days = 365
default_crl_days = 365
policy = policy_node
unique_subject = no
preserve = yes
email_in_dn = no
copy_extensions = none
x509_extensions = node_cert

[ policy_node ]
organizationName = supplied
commonName = supplied

[ node_cert ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid, issuer

[ req ]
distinguished_name = req_dn

[ req_dn ]

[ identity_ca_ext ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign
subjectKeyIdentifier = hash

[ permissions_ca_ext ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, digitalSignature, keyCertSign, cRLSign
subjectKeyIdentifier = hash
)";

constexpr int kCaValidityFactor = 10;  // the CAs outlive 10 rounds of node certificates

// The files of one node folder that are copies of the deployment's.
constexpr const char* kSharedCopies[] = {"identity_ca.pem", "permissions_ca.pem", "governance.p7s",
                                         "identity_ca.crl"};

std::string errno_text() { return std::strerror(errno); }

struct Paths {
  explicit Paths(const fs::path& out_dir) : shown(out_dir), root(fs::absolute(out_dir)) {}
  fs::path shown;  // as the user wrote it
  fs::path root;

  fs::path ca() const { return root / "ca"; }
  fs::path cnf() const { return ca() / "openssl.cnf"; }
  fs::path identity_key() const { return ca() / "identity_ca.key"; }
  fs::path identity_pem() const { return ca() / "identity_ca.pem"; }
  fs::path permissions_key() const { return ca() / "permissions_ca.key"; }
  fs::path permissions_pem() const { return ca() / "permissions_ca.pem"; }
  fs::path crl() const { return ca() / "identity_ca.crl"; }
  fs::path governance_xml() const { return root / "governance.xml"; }
  fs::path governance_p7s() const { return root / "governance.p7s"; }
  fs::path record() const { return root / "deployment.yaml"; }
  fs::path revoked() const { return root / "revoked.txt"; }
  fs::path nodes() const { return root / "nodes"; }
  fs::path node(const std::string& name) const { return nodes() / name; }
  // Where the shared original of a node folder's copy `file` is.
  fs::path original(const std::string& file) const {
    return file == "governance.p7s" ? governance_p7s() : ca() / file;
  }

  std::string show(const fs::path& path) const {
    return (shown / path.lexically_relative(root)).lexically_normal().string();
  }
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read: " + errno_text());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Writes `text` to a temporary beside `path`, then renames it over `path`.
void write_text(const fs::path& path, const std::string& text, mode_t mode = 0644) {
  const fs::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) throw std::runtime_error(tmp.string() + ": cannot be created: " + errno_text());
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = errno_text();
      ::close(fd);
      throw std::runtime_error(tmp.string() + ": write failed: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw std::runtime_error(tmp.string() + ": close failed: " + errno_text());
  fs::rename(tmp, path);
}

std::string trim(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' '))
    text.pop_back();
  return text;
}

std::string without_cr(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text)
    if (c != '\r') out += c;
  return out;
}

// Why openssl failed, from its stderr: the reasons of OpenSSL 3's error lines
// ("...:error:10800065:PKCS7 routines:PKCS7_signatureVerify:digest failure:file:line:") and
// `openssl verify`'s "error 23 at 0 depth lookup: certificate revoked"; else its last line.
std::string reason(const ProcessResult& result) {
  std::istringstream lines(result.err);
  std::string line, last, reasons;
  const auto add = [&](const std::string& why) {
    if (reasons.find(why) == std::string::npos) reasons += (reasons.empty() ? "" : "; ") + why;
  };
  while (std::getline(lines, line)) {
    line = trim(line);
    if (line.empty()) continue;
    last = line;
    if (const auto at = line.find(":error:"); at != std::string::npos) {
      std::vector<std::string> fields;  // code, library, function, reason, file, line
      std::istringstream split(line.substr(at + 7));
      std::string field;
      while (std::getline(split, field, ':')) fields.push_back(field);
      if (fields.size() >= 4) add(fields[3]);
    } else if (line.rfind("error ", 0) == 0 && line.find(" at ") != std::string::npos) {
      add(line.substr(6));
    }
  }
  if (!reasons.empty()) return reasons;
  return last.empty() ? "exit status " + std::to_string(result.status) : last;
}

std::vector<std::string> read_revoked(const fs::path& file) {
  std::vector<std::string> names;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    names.push_back(line.substr(0, line.find_first_of(" \t")));
  }
  return names;
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

// The `openssl` steps, over one output folder.
class Issuer {
 public:
  Issuer(const Paths& paths, const PkiOptions& options) : p_(paths), ssl_(options.openssl) {}

  const Openssl& ssl() const { return ssl_; }

  // An EC P-256 private key, never readable by others (umask 077 in the child, and 0600).
  void make_key(const fs::path& key) const {
    ProcessOptions o;
    o.umask = 077;
    ssl_.run({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-pkeyopt",
              "ec_param_enc:named_curve", "-out", key.string()},
             "generating the key " + p_.show(key), o);
    fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  }

  void make_ca(const fs::path& key, const fs::path& pem, const std::string& subject,
               const std::string& extensions, int days) const {
    make_key(key);
    ssl_.run({"req", "-config", p_.cnf().string(), "-x509", "-new", "-key", key.string(), "-subj",
              subject, "-days", std::to_string(days), "-sha256", "-extensions", extensions, "-out",
              pem.string()},
             "making the CA certificate " + p_.show(pem));
  }

  // A certificate for `name` signed by the identity CA (a new serial from ca/serial);
  // returns its serial.
  std::string issue(const std::string& name, const fs::path& key, const fs::path& cert,
                    int days) const {
    const fs::path csr = cert.string() + ".csr";
    ssl_.run({"req", "-config", p_.cnf().string(), "-new", "-key", key.string(), "-subj",
              openssl_subject(name), "-out", csr.string()},
             "making the certificate request of " + name);
    ssl_.run({"ca", "-batch", "-config", "openssl.cnf", "-in", csr.string(), "-out", cert.string(),
              "-days", std::to_string(days), "-notext"},
             "signing the certificate of " + name + " with the identity CA", in_ca());
    fs::remove(csr);
    const std::string subject = subject_of(cert);
    if (subject != subject_name(name))
      throw std::runtime_error(p_.show(cert) + ": the subject prints as '" + subject + "', not '" +
                               subject_name(name) +
                               "': the vendors would not match it with the permissions");
    return serial_of(cert);
  }

  // S/MIME signed by the permissions CA, in the form both vendors read
  // (`openssl smime -sign -text`: multipart/signed, text/plain content).
  void sign(const fs::path& xml, const fs::path& p7s) const {
    const fs::path tmp = p7s.string() + ".tmp";
    ssl_.run({"smime", "-sign", "-text", "-md", "sha256", "-in", xml.string(), "-out", tmp.string(),
              "-signer", p_.permissions_pem().string(), "-inkey", p_.permissions_key().string()},
             "signing " + p_.show(xml) + " with the permissions CA");
    fs::rename(tmp, p7s);
  }

  void write_signed(const fs::path& xml, const fs::path& p7s, const std::string& text) const {
    write_text(xml, text);
    sign(xml, p7s);
  }

  // ca/identity_ca.crl, valid for `days` (an expired CRL fails every verification that
  // checks it).
  void make_crl(int days) const {
    const fs::path tmp = p_.crl().string() + ".tmp";
    ssl_.run({"ca", "-gencrl", "-config", "openssl.cnf", "-crldays", std::to_string(days), "-out",
              tmp.string()},
             "making the CRL " + p_.show(p_.crl()), in_ca());
    fs::rename(tmp, p_.crl());
  }

  void revoke_serial(const std::string& serial) const {
    ssl_.run({"ca", "-config", "openssl.cnf", "-revoke", "issued/" + serial + ".pem"},
             "revoking the certificate " + serial, in_ca());
  }

  std::string subject_of(const fs::path& cert) const {
    auto out =
        trim(ssl_.run({"x509", "-in", cert.string(), "-noout", "-subject", "-nameopt", "RFC2253"},
                      "reading the subject of " + p_.show(cert)));
    return out.rfind("subject=", 0) == 0 ? out.substr(8) : out;
  }

  std::string serial_of(const fs::path& cert) const {
    auto out = trim(ssl_.run({"x509", "-in", cert.string(), "-noout", "-serial"},
                             "reading the serial of " + p_.show(cert)));
    return out.rfind("serial=", 0) == 0 ? out.substr(7) : out;
  }

  // A node folder made in a temporary beside it, renamed into place when complete.
  std::string make_node(const Deployment& d, const Node& node) const {
    const fs::path dir = p_.node(node.name);
    if (fs::exists(dir)) throw UsageError(p_.show(dir) + " exists already");
    const fs::path tmp = p_.nodes() / ("." + node.name + ".new");
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    make_key(tmp / "key.pem");
    const std::string serial = issue(node.name, tmp / "key.pem", tmp / "cert.pem", d.validity_days);
    write_signed(tmp / "permissions.xml", tmp / "permissions.p7s",
                 permissions_xml(node.name, role_rules(node.role), d.domains,
                                 validity_from_now(d.validity_days)));
    for (const char* file : kSharedCopies)
      fs::copy_file(p_.original(file), tmp / file, fs::copy_options::overwrite_existing);
    fs::rename(tmp, dir);
    return serial;
  }

 private:
  ProcessOptions in_ca() const {
    ProcessOptions o;
    o.cwd = p_.ca();
    return o;
  }

  const Paths& p_;
  Openssl ssl_;
};

std::string node_line(const Paths& p, const Node& node, const std::string& serial) {
  return "  " + p.show(p.node(node.name)) + "/  " + std::string(to_string(node.role)) + ", " +
         subject_name(node.name) + ", serial " + serial;
}

constexpr const char* kDeviceFiles =
    "each node folder is all its device needs: key.pem (secret, mode 0600), cert.pem, "
    "permissions.p7s, governance.p7s, identity_ca.pem, permissions_ca.pem, identity_ca.crl";

Deployment load_record(const Paths& p) {
  if (!fs::exists(p.record()))
    throw UsageError(p.show(p.record()) + " is missing: is " + p.shown.string() +
                     " a folder made by `sensornet-pki init`?");
  return load_deployment(p.record());
}

const Node& find_node(const Deployment& d, const Paths& p, const std::string& name) {
  const Node* node = d.find(name);
  if (node == nullptr) {
    std::string names;
    for (const auto& n : d.nodes) names += (names.empty() ? "" : ", ") + n.name;
    throw UsageError("no node '" + name + "' in " + p.show(p.record()) + " (" + names + ")");
  }
  return *node;
}

// Serials of the certificates issued to `name` that the CA database still lists as valid.
std::vector<std::string> valid_serials(const Paths& p, const std::string& name) {
  std::vector<std::string> serials;
  std::istringstream index(read_text(p.ca() / "index.txt"));
  std::string line;
  const std::string subject = openssl_subject(name);
  while (std::getline(index, line)) {
    std::vector<std::string> fields;
    std::istringstream split(line);
    std::string field;
    while (std::getline(split, field, '\t')) fields.push_back(field);
    // status, expiry, revocation, serial, file, subject
    if (fields.size() >= 6 && fields[0] == "V" && fields[5] == subject)
      serials.push_back(fields[3]);
  }
  return serials;
}

std::string utc_now() { return xml_datetime(std::chrono::system_clock::now()) + "Z"; }

// "YYYY-MM-DDTHH:MM:SS" (UTC) as seconds since the epoch; -1 when malformed.
int64_t parse_utc(const std::string& text) {
  std::tm t{};
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d", &t.tm_year, &t.tm_mon, &t.tm_mday,
                  &t.tm_hour, &t.tm_min, &t.tm_sec) != 6)
    return -1;
  t.tm_year -= 1900;
  t.tm_mon -= 1;
  return static_cast<int64_t>(timegm(&t));
}

}  // namespace

std::vector<std::string> revoked_names(const std::filesystem::path& out_dir) {
  return read_revoked(Paths(out_dir).revoked());
}

Summary init(const Deployment& d, const std::filesystem::path& out_dir, const PkiOptions& options) {
  const Paths p(out_dir);
  if (fs::exists(p.ca())) {
    if (!options.force)
      throw UsageError(p.show(p.ca()) +
                       " exists: this folder holds a PKI already (new nodes: `sensornet-pki "
                       "add`; replace everything it issued: `init --force`)");
    spdlog::warn("--force: replacing the PKI in {}", p.shown.string());
    for (const char* issued :
         {"ca", "nodes", "governance.xml", "governance.p7s", "deployment.yaml", "revoked.txt"})
      fs::remove_all(p.root / issued);
  }
  fs::create_directories(p.root);
  fs::create_directory(p.ca());
  fs::permissions(p.ca(), fs::perms::owner_all, fs::perm_options::replace);  // the CA keys
  fs::create_directory(p.ca() / "issued");
  fs::create_directory(p.nodes());
  write_text(p.cnf(), kOpensslCnf);
  write_text(p.ca() / "index.txt", "");
  write_text(p.ca() / "serial", "1000\n");
  write_text(p.ca() / "crlnumber", "1000\n");

  const Issuer is(p, options);
  const int ca_days = d.validity_days * kCaValidityFactor;
  spdlog::info("making the identity CA and the permissions CA ({} days)", ca_days);
  is.make_ca(p.identity_key(), p.identity_pem(), openssl_identity_ca_subject(d.name),
             "identity_ca_ext", ca_days);
  is.make_ca(p.permissions_key(), p.permissions_pem(), openssl_permissions_ca_subject(d.name),
             "permissions_ca_ext", ca_days);
  is.make_crl(d.validity_days);
  is.write_signed(p.governance_xml(), p.governance_p7s(), governance_xml(d.domains, d.protection));

  std::string domains;
  for (const auto id : d.domains) domains += (domains.empty() ? "" : ",") + std::to_string(id);
  Summary s{"sensornet-pki init: deployment " + d.name + ", domain " + domains + ", protection " +
                std::string(to_string(d.protection)) + ", nodes valid " +
                std::to_string(d.validity_days) + " days, CAs " + std::to_string(ca_days) +
                " days, in " + p.shown.string(),
            "  " + p.show(p.identity_pem()) + "  " + identity_ca_subject(d.name) + " (its key " +
                p.show(p.identity_key()) + ": keep it off the devices)",
            "  " + p.show(p.permissions_pem()) + "  " + permissions_ca_subject(d.name) +
                " (its key " + p.show(p.permissions_key()) + ": the same)",
            "  " + p.show(p.crl()) + "  the identity CA's CRL (empty)",
            "  " + p.show(p.governance_xml()) + ", " + p.show(p.governance_p7s()) +
                "  governance (protection " + std::string(to_string(d.protection)) + ")"};
  for (const auto& node : d.nodes) {
    spdlog::info("issuing {} ({})", node.name, to_string(node.role));
    s.push_back(node_line(p, node, is.make_node(d, node)));
  }
  write_text(p.record(), deployment_yaml(d));
  s.push_back("  " + p.show(p.record()) + "  the deployment as issued");
  s.push_back(kDeviceFiles);
  return s;
}

Summary add(const Deployment& d, const std::filesystem::path& out_dir, const PkiOptions& options) {
  const Paths p(out_dir);
  Deployment record = load_record(p);
  const auto differs = [&](const std::string& key, const std::string& was, const std::string& now) {
    if (was != now)
      throw UsageError(key + " is '" + now + "' but " + p.show(p.record()) + " was issued with '" +
                       was + "': changing it needs everything signed again (init --force)");
  };
  differs("deployment", record.name, d.name);
  differs("protection", std::string(to_string(record.protection)),
          std::string(to_string(d.protection)));
  std::string was, now;
  for (const auto id : record.domains) was += std::to_string(id) + " ";
  for (const auto id : d.domains) now += std::to_string(id) + " ";
  differs("domain", trim(was), trim(now));

  std::vector<Node> added;
  for (const auto& node : d.nodes) {
    if (const Node* old = record.find(node.name)) {
      if (old->role != node.role)
        throw UsageError("node '" + node.name + "' has role " + std::string(to_string(node.role)) +
                         " but was issued as " + std::string(to_string(old->role)) +
                         ": add leaves existing nodes untouched (revoke it and add it under a "
                         "new name)");
    } else {
      if (fs::exists(p.node(node.name)))
        throw UsageError(p.show(p.node(node.name)) + " exists but '" + node.name + "' is not in " +
                         p.show(p.record()));
      added.push_back(node);
    }
  }
  Summary s;
  if (added.empty()) {
    s.push_back("sensornet-pki add: no new node in the deployment; nothing written");
    return s;
  }
  s.push_back("sensornet-pki add: " + std::to_string(added.size()) + " new node(s) in " +
              p.shown.string() + " (nothing else signed again)");
  const Issuer is(p, options);
  record.validity_days = d.validity_days;  // the new nodes', and from now on rotate's
  for (const auto& node : added) {
    spdlog::info("issuing {} ({})", node.name, to_string(node.role));
    s.push_back(node_line(p, node, is.make_node(record, node)));
    record.nodes.push_back(node);
    write_text(p.record(), deployment_yaml(record));  // after each: a failure keeps what was made
  }
  for (const auto& node : record.nodes)
    if (d.find(node.name) == nullptr)
      s.push_back("  note: " + node.name +
                  " is no longer in the deployment file; it stays "
                  "issued (revoke it to end it)");
  s.push_back(kDeviceFiles);
  return s;
}

Summary rotate(const std::filesystem::path& out_dir, const std::string& name,
               const PkiOptions& options) {
  const Paths p(out_dir);
  const Deployment d = load_record(p);
  const Node& node = find_node(d, p, name);
  if (contains(read_revoked(p.revoked()), name))
    throw UsageError(name + " is revoked (" + p.show(p.revoked()) +
                     "): give the device a new name with `sensornet-pki add`");
  const fs::path dir = p.node(name);
  if (!fs::exists(dir / "cert.pem")) throw UsageError(p.show(dir / "cert.pem") + " is missing");

  const Issuer is(p, options);
  const std::string old_serial = is.serial_of(dir / "cert.pem");
  spdlog::info("rotating {}: a new key and certificate", name);
  is.make_key(dir / "key.pem.new");
  const std::string serial =
      is.issue(name, dir / "key.pem.new", dir / "cert.pem.new", d.validity_days);
  const Validity validity = validity_from_now(d.validity_days);
  is.write_signed(dir / "permissions.xml.new", dir / "permissions.p7s.new",
                  permissions_xml(name, role_rules(node.role), d.domains, validity));
  fs::rename(dir / "cert.pem", dir / "cert.pem.old");
  fs::rename(dir / "cert.pem.new", dir / "cert.pem");
  fs::rename(dir / "key.pem.new", dir / "key.pem");
  fs::rename(dir / "permissions.xml.new", dir / "permissions.xml");
  fs::rename(dir / "permissions.p7s.new", dir / "permissions.p7s");
  return {"sensornet-pki rotate: " + name + ": serial " + old_serial + " -> " + serial,
          "  " + p.show(dir / "key.pem") + ", " + p.show(dir / "cert.pem") +
              "  new key and "
              "certificate",
          "  " + p.show(dir / "permissions.p7s") + "  signed again, valid " +
              xml_datetime(validity.not_before) + " to " + xml_datetime(validity.not_after) +
              " (UTC)",
          "  " + p.show(dir / "cert.pem.old") + "  the previous certificate (serial " + old_serial +
              "), still valid: revoke the node to end it",
          "give the device its new key.pem, cert.pem and permissions.p7s"};
}

Summary revoke(const std::filesystem::path& out_dir, const std::string& name,
               const PkiOptions& options) {
  const Paths p(out_dir);
  const Deployment d = load_record(p);
  find_node(d, p, name);
  if (contains(read_revoked(p.revoked()), name))
    throw UsageError(name + " is revoked already (" + p.show(p.revoked()) + ")");
  const fs::path dir = p.node(name);
  const Issuer is(p, options);

  const auto serials = valid_serials(p, name);
  for (const auto& serial : serials) is.revoke_serial(serial);
  is.make_crl(d.validity_days);
  for (const auto& node : d.nodes)
    if (fs::exists(p.node(node.name)))
      fs::copy_file(p.crl(), p.node(node.name) / "identity_ca.crl",
                    fs::copy_options::overwrite_existing);

  // Until when what the node had stays usable where the CRL is not loaded.
  const std::string old_not_after =
      fs::exists(dir / "permissions.xml")
          ? element_text(read_text(dir / "permissions.xml"), "not_after") + " (UTC)"
          : "its not_after";
  std::string cert_end = "it expires";
  if (fs::exists(dir / "cert.pem")) {
    cert_end = trim(is.ssl().run({"x509", "-in", (dir / "cert.pem").string(), "-noout", "-enddate"},
                                 "reading the end date of " + p.show(dir / "cert.pem")));
    if (cert_end.rfind("notAfter=", 0) == 0) cert_end = cert_end.substr(9);
  }
  const Validity validity = validity_from_now(d.validity_days);
  is.write_signed(dir / "permissions.xml", dir / "permissions.p7s",
                  revoked_permissions_xml(name, validity));
  const bool had_key = fs::remove(dir / "key.pem");

  std::string list;
  for (const auto& serial : serials) list += (list.empty() ? "" : ",") + serial;
  std::string revoked = fs::exists(p.revoked()) ? read_text(p.revoked())
                                                : "# name\tsubject\trevoked (UTC)\tserials\n";
  revoked += name + "\t" + subject_name(name) + "\t" + utc_now() + "\t" + list + "\n";
  write_text(p.revoked(), revoked);

  return {
      "sensornet-pki revoke: " + name + " (" + subject_name(name) + ")",
      "  " + p.show(p.crl()) + "  lists its certificate(s) " + (list.empty() ? "(none)" : list) +
          "; copied into every node folder",
      "  " + p.show(dir / "permissions.p7s") + "  replaced: no allow rule, default DENY",
      "  " + p.show(dir / "key.pem") + (had_key ? "  deleted" : "  was not there"),
      "  " + p.show(p.revoked()) + "  lists it",
      "Running devices must get the new files. Only devices whose participants load the CRL "
      "refuse " +
          name +
          " (both vendors check it when configured: Fast DDS property "
          "dds.sec.auth.builtin.PKI-DH.identity_crl=file://.../identity_ca.crl, Cyclone property "
          "org.eclipse.cyclonedds.sec.auth.crl=file:.../identity_ca.crl or <CRL> under "
          "Domain/Security/Authentication).",
      "Without it, whoever holds the old key can still authenticate until its certificate "
      "expires (" +
          cert_end + ") and present the old signed permissions.p7s until " + old_not_after +
          ": DDS Security 1.1 has no other way to withdraw a signed permissions document."};
}

CheckResult check(const std::filesystem::path& out_dir, const std::optional<std::string>& name,
                  const PkiOptions& options) {
  const Paths p(out_dir);
  CheckResult r;
  const auto problem = [&](const fs::path& file, const std::string& what) {
    r.problems.push_back(p.show(file) + ": " + what);
  };
  Deployment d;
  try {
    d = load_record(p);
  } catch (const DeploymentError& e) {
    r.problems.push_back(e.what());
    return r;
  }
  std::vector<const Node*> nodes;
  if (name)
    nodes.push_back(&find_node(d, p, *name));
  else
    for (const auto& node : d.nodes) nodes.push_back(&node);
  const auto revoked = read_revoked(p.revoked());
  const Issuer is(p, options);
  const Openssl& ssl = is.ssl();

  const auto exists = [&](const fs::path& file) {
    if (fs::exists(file)) return true;
    problem(file, "missing");
    return false;
  };
  const auto key_mode = [&](const fs::path& key) {
    struct stat st {};
    if (::stat(key.c_str(), &st) != 0) return;
    const unsigned mode = st.st_mode & 0777U;
    if (mode != 0600U) {
      char text[8];
      std::snprintf(text, sizeof text, "%04o", mode);
      problem(key, std::string("mode is ") + text + ", must be 0600");
    }
  };
  const auto key_matches = [&](const fs::path& key, const fs::path& cert) {
    const auto from_key = ssl.try_run({"pkey", "-in", key.string(), "-pubout"});
    const auto from_cert = ssl.try_run({"x509", "-in", cert.string(), "-noout", "-pubkey"});
    if (from_key.status != 0)
      problem(key, "not a readable private key: " + reason(from_key));
    else if (from_cert.status != 0)
      problem(cert, "not a readable certificate: " + reason(from_cert));
    else if (from_key.out != from_cert.out)
      problem(key, "does not match " + p.show(cert));
  };
  const auto same_as = [&](const fs::path& copy, const fs::path& original) {
    if (exists(copy) && fs::exists(original) && read_text(copy) != read_text(original))
      problem(copy, "differs from " + p.show(original));
  };
  // The signed content when `p7s` verifies against the permissions CA and equals `xml`.
  const auto signed_document = [&](const fs::path& p7s, const fs::path& xml) -> std::string {
    if (!exists(p7s)) return "";
    const auto v = ssl.try_run({"smime", "-verify", "-text", "-in", p7s.string(), "-CAfile",
                                p.permissions_pem().string(), "-no-CApath", "-no-CAstore"});
    if (v.status != 0) {
      problem(p7s, "does not verify against " + p.show(p.permissions_pem()) + ": " + reason(v));
      return "";
    }
    const std::string content = without_cr(v.out);
    if (exists(xml) && content != read_text(xml))
      problem(xml, "differs from what " + p.show(p7s) + " signs");
    return content;
  };

  // The CAs, the CRL, the governance document.
  for (const auto& [key, pem] : {std::pair{p.identity_key(), p.identity_pem()},
                                 std::pair{p.permissions_key(), p.permissions_pem()}}) {
    if (exists(key) && exists(pem)) {
      key_mode(key);
      key_matches(key, pem);
    }
  }
  const bool have_crl = exists(p.crl());
  if (have_crl) {
    const auto v = ssl.try_run(
        {"crl", "-in", p.crl().string(), "-CAfile", p.identity_pem().string(), "-noout"});
    if (v.status != 0) problem(p.crl(), "does not verify against the identity CA: " + reason(v));
  }
  if (!signed_document(p.governance_p7s(), p.governance_xml()).empty())
    r.checked.push_back(p.show(p.governance_p7s()) + ": signed by the permissions CA");

  const auto now = std::chrono::duration_cast<std::chrono::seconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  for (const Node* node : nodes) {
    const std::size_t before = r.problems.size();
    const fs::path dir = p.node(node->name);
    if (!exists(dir)) continue;
    const bool is_revoked = contains(revoked, node->name);
    const fs::path cert = dir / "cert.pem", key = dir / "key.pem";
    for (const char* file : kSharedCopies) same_as(dir / file, p.original(file));

    if (exists(cert)) {
      // Only our CA: no system trust store (-no-CApath, -no-CAstore).
      std::vector<std::string> verify{"verify", "-CAfile", p.identity_pem().string(), "-no-CApath",
                                      "-no-CAstore"};
      if (have_crl) verify.insert(verify.end(), {"-crl_check", "-CRLfile", p.crl().string()});
      verify.push_back(cert.string());
      const auto v = ssl.try_run(verify);
      if (!is_revoked && v.status != 0)
        problem(cert, "does not verify against " + p.show(p.identity_pem()) +
                          (have_crl ? " and its CRL" : "") + ": " + reason(v));
      if (is_revoked && v.status == 0 && have_crl)
        problem(cert, node->name + " is revoked but its certificate is not in the CRL");
      const auto subject =
          ssl.try_run({"x509", "-in", cert.string(), "-noout", "-subject", "-nameopt", "RFC2253"});
      std::string printed = trim(subject.out);
      if (printed.rfind("subject=", 0) == 0) printed = printed.substr(8);
      if (subject.status == 0 && printed != subject_name(node->name))
        problem(cert, "subject is '" + printed + "', must be '" + subject_name(node->name) +
                          "' (as the permissions grant)");
    }
    if (is_revoked) {
      if (fs::exists(key)) problem(key, node->name + " is revoked but its key is still here");
    } else if (exists(key)) {
      key_mode(key);
      if (fs::exists(cert)) key_matches(key, cert);
    }

    const std::string doc = signed_document(dir / "permissions.p7s", dir / "permissions.xml");
    if (!doc.empty()) {
      if (element_text(doc, "subject_name") != subject_name(node->name))
        problem(dir / "permissions.p7s", "grants '" + element_text(doc, "subject_name") +
                                             "', not '" + subject_name(node->name) + "'");
      if (is_revoked && doc.find("<allow_rule>") != std::string::npos)
        problem(dir / "permissions.p7s", node->name + " is revoked but this still allows");
      const std::string not_after = element_text(doc, "not_after");
      const int64_t until = parse_utc(not_after);
      if (until < 0)
        problem(dir / "permissions.p7s", "not_after '" + not_after + "' is not a date");
      else if (until < now)
        problem(dir / "permissions.p7s", "expired on " + not_after + " (UTC)");
    }
    if (r.problems.size() == before)
      r.checked.push_back(p.show(dir) + ": " + (is_revoked ? "revoked, " : "") + "ok");
  }
  return r;
}

}  // namespace sensornet::pki

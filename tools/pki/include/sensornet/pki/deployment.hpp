#pragma once
// The deployment file of sensornet-pki: which nodes exist, their roles, the DDS domains and
// how much of the traffic DDS Security protects. Read strictly: an unknown key, an unknown
// role, a duplicate or bad name or an out-of-range value throws DeploymentError naming the
// file, the key and the node.
//
//   deployment: demo          # the CA subjects: "CN=demo Identity CA,O=sensornet"
//   domain: 0                 # or a list of ids, 0..230
//   protection: encrypt       # encrypt (default) | sign | none
//   validity_days: 365        # certificates and permissions, 1..3650
//   nodes:
//     - {name: s-corridor, role: sensor}

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sensornet::pki {

class DeploymentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Role {
  kSensor,
  kDriver,
  kRobot,
  kFusion,
  kRecorder,
  kReplayer,
  kBridge,
  kRos2,
  kBench,
};

// Every role, in the order of the table in role_rules().
const std::vector<Role>& all_roles();
std::string_view to_string(Role role);
std::optional<Role> parse_role(std::string_view text);

// What a role may do: DDS topic names or DDS Security fnmatch expressions ("*" matches
// '/' too in both vendors' matchers). Everything else is denied.
struct RoleRules {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

// The one table of what each role publishes and subscribes to (docs and tests use it).
RoleRules role_rules(Role role);

// Governance protection kinds (documents.hpp says which element gets which).
enum class Protection { kEncrypt, kSign, kNone };
std::string_view to_string(Protection protection);
std::optional<Protection> parse_protection(std::string_view text);

struct Node {
  std::string name;  // [A-Za-z0-9._-]+, at most kMaxNameLength
  Role role = Role::kSensor;
};

inline constexpr std::size_t kMaxNameLength = 48;  // CN is at most 64 characters
inline constexpr uint32_t kMaxDomainId = 230;      // Cyclone's access control parser's limit
inline constexpr int kMaxValidityDays = 3650;

struct Deployment {
  std::string name;
  std::vector<uint32_t> domains{0};  // unique, non-empty
  Protection protection = Protection::kEncrypt;
  int validity_days = 365;
  std::vector<Node> nodes;  // unique names, non-empty

  const Node* find(std::string_view node_name) const;
};

// True when `name` is non-empty, at most kMaxNameLength long and only [A-Za-z0-9._-].
bool valid_name(std::string_view name);

// Parses deployment YAML; `source` names it in errors (a file name).
Deployment parse_deployment(const std::string& yaml_text, const std::string& source);
Deployment load_deployment(const std::filesystem::path& file);

// The deployment as YAML that parse_deployment() reads back to the same value (sensornet-pki
// keeps one in OUT_DIR/deployment.yaml: what was issued).
std::string deployment_yaml(const Deployment& deployment);

}  // namespace sensornet::pki

#include "sensornet/pki/deployment.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

namespace sensornet::pki {
namespace {

constexpr std::array<std::pair<Role, std::string_view>, 9> kRoleNames{{
    {Role::kSensor, "sensor"},
    {Role::kDriver, "driver"},
    {Role::kRobot, "robot"},
    {Role::kFusion, "fusion"},
    {Role::kRecorder, "recorder"},
    {Role::kReplayer, "replayer"},
    {Role::kBridge, "bridge"},
    {Role::kRos2, "ros2"},
    {Role::kBench, "bench"},
}};

constexpr std::array<std::pair<Protection, std::string_view>, 3> kProtectionNames{{
    {Protection::kEncrypt, "encrypt"},
    {Protection::kSign, "sign"},
    {Protection::kNone, "none"},
}};

// The name of `value` in a table of (value, name), and the value of `name`.
template <class E, std::size_t N>
std::string_view name_in(const std::array<std::pair<E, std::string_view>, N>& table, E value) {
  for (const auto& [v, name] : table)
    if (v == value) return name;
  return "unknown";
}
template <class E, std::size_t N>
std::optional<E> value_in(const std::array<std::pair<E, std::string_view>, N>& table,
                          std::string_view name) {
  for (const auto& [v, n] : table)
    if (n == name) return v;
  return std::nullopt;
}

std::string role_list() {
  std::string out;
  for (const auto& [role, name] : kRoleNames) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

// Errors name the file, then where in it: "deploy.yaml: nodes[2] 'robot': role: ...".
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw DeploymentError(source_ + ": " + (where.empty() ? "" : where + ": ") + what);
  }

  static std::string line_of(const YAML::Node& node) {
    return "line " + std::to_string(node.Mark().line + 1);
  }

  void only_keys(const YAML::Node& map, const std::set<std::string>& known,
                 const std::string& where) const {
    for (const auto& entry : map) {
      const auto key = entry.first.as<std::string>();
      if (known.count(key) == 0) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(where,
             "unknown key '" + key + "' (" + line_of(entry.first) + "; known: " + list + ")");
      }
    }
  }

  std::string scalar(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected a string (" + line_of(node) + ")");
    return node.as<std::string>();
  }

  int64_t integer(const YAML::Node& node, const std::string& key, int64_t lo, int64_t hi) const {
    if (!node.IsScalar()) fail(key, "expected an integer (" + line_of(node) + ")");
    int64_t value = 0;
    try {
      value = node.as<int64_t>();
    } catch (const YAML::Exception&) {
      fail(key,
           "expected an integer, not '" + node.as<std::string>() + "' (" + line_of(node) + ")");
    }
    if (value < lo || value > hi)
      fail(key, std::to_string(value) + " is out of range [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "] (" + line_of(node) + ")");
    return value;
  }

 private:
  std::string source_;
};

}  // namespace

const std::vector<Role>& all_roles() {
  static const std::vector<Role> roles = [] {
    std::vector<Role> out;
    for (const auto& [role, name] : kRoleNames) out.push_back(role);
    return out;
  }();
  return roles;
}

std::string_view to_string(Role role) { return name_in(kRoleNames, role); }

std::optional<Role> parse_role(std::string_view text) { return value_in(kRoleNames, text); }

std::string_view to_string(Protection protection) { return name_in(kProtectionNames, protection); }

std::optional<Protection> parse_protection(std::string_view text) {
  return value_in(kProtectionNames, text);
}

RoleRules role_rules(Role role) {
  switch (role) {
    case Role::kSensor:
      return {{"sensornet/sensor/scan", "sensornet/sensor/local_map", "sensornet/sensor/motion",
               "sensornet/status"},
              {}};
    case Role::kDriver:  // the robot's hardware driver, or sensornet-sim-robot
      return {{"sensornet/robot/odom", "sensornet/robot/scan", "sensornet/status"}, {}};
    case Role::kRobot:  // robot_node
      return {{"sensornet/robot/pose", "sensornet/robot/trajectory", "sensornet/robot/map",
               "sensornet/robot/graph", "sensornet/robot/submap", "sensornet/status"},
              {"sensornet/robot/odom", "sensornet/robot/scan", "sensornet/sensor/local_map",
               "sensornet/fusion/sensor_pose"}};
    case Role::kFusion:  // fusion_server
      return {{"sensornet/fusion/sensor_pose", "sensornet/fusion/global_map", "sensornet/status"},
              {"sensornet/sensor/scan", "sensornet/sensor/local_map", "sensornet/sensor/motion",
               "sensornet/robot/map", "sensornet/robot/graph", "sensornet/robot/submap",
               "sensornet/status"}};
    case Role::kRecorder:  // sensornet-record: every topic
      return {{}, {"*"}};
    case Role::kReplayer:  // sensornet-replay
      return {{"sensornet/*"}, {}};
    case Role::kBridge:  // sensornet-bridge (Foxglove): a read-only view
      return {{}, {"sensornet/*"}};
    case Role::kRos2:  // sensornet-ros2: republishes under the ROS 2 names
      return {{"rt/*"}, {"sensornet/*"}};
    case Role::kBench:  // sensornet-dds-bench --security: each side both writes and reads
      return {{"sensornet/bench/*"}, {"sensornet/bench/*"}};
  }
  return {};
}

const Node* Deployment::find(std::string_view node_name) const {
  for (const auto& node : nodes)
    if (node.name == node_name) return &node;
  return nullptr;
}

bool valid_name(std::string_view name) {
  if (name.empty() || name.size() > kMaxNameLength) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
}

Deployment parse_deployment(const std::string& yaml_text, const std::string& source) {
  const Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    r.fail("", "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) r.fail("", "expected a mapping with deployment, domain, protection, ...");
  r.only_keys(root, {"deployment", "domain", "protection", "validity_days", "nodes"}, "");

  Deployment d;
  if (!root["deployment"]) r.fail("deployment", "is required (a name for the CA subjects)");
  d.name = r.scalar(root["deployment"], "deployment");
  if (!valid_name(d.name))
    r.fail("deployment", "'" + d.name + "' must be 1 to " + std::to_string(kMaxNameLength) +
                             " characters of A-Z a-z 0-9 . _ -");

  if (const auto domain = root["domain"]) {
    d.domains.clear();
    if (domain.IsSequence()) {
      if (domain.size() == 0) r.fail("domain", "the list is empty");
      for (std::size_t i = 0; i < domain.size(); ++i) {
        const auto key = "domain[" + std::to_string(i) + "]";
        const auto id = static_cast<uint32_t>(r.integer(domain[i], key, 0, kMaxDomainId));
        if (std::find(d.domains.begin(), d.domains.end(), id) != d.domains.end())
          r.fail(key, "domain " + std::to_string(id) + " is listed twice");
        d.domains.push_back(id);
      }
    } else {
      d.domains.push_back(static_cast<uint32_t>(r.integer(domain, "domain", 0, kMaxDomainId)));
    }
  }

  if (const auto protection = root["protection"]) {
    const auto text = r.scalar(protection, "protection");
    const auto parsed = parse_protection(text);
    if (!parsed) r.fail("protection", "'" + text + "' is not one of encrypt, sign, none");
    d.protection = *parsed;
  }

  if (const auto days = root["validity_days"])
    d.validity_days = static_cast<int>(r.integer(days, "validity_days", 1, kMaxValidityDays));

  const auto nodes = root["nodes"];
  if (!nodes) r.fail("nodes", "is required (a list of {name, role})");
  if (!nodes.IsSequence() || nodes.size() == 0)
    r.fail("nodes", "expected a non-empty list of {name, role} (" + Reader::line_of(nodes) + ")");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto& item = nodes[i];
    std::string where = "nodes[" + std::to_string(i) + "]";
    if (!item.IsMap()) r.fail(where, "expected {name, role} (" + Reader::line_of(item) + ")");
    if (!item["name"]) r.fail(where, "name is required");
    Node node;
    node.name = r.scalar(item["name"], where + ".name");
    if (!valid_name(node.name))
      r.fail(where + ".name", "'" + node.name + "' must be 1 to " + std::to_string(kMaxNameLength) +
                                  " characters of A-Z a-z 0-9 . _ - (" +
                                  Reader::line_of(item["name"]) + ")");
    where += " '" + node.name + "'";
    r.only_keys(item, {"name", "role"}, where);
    if (d.find(node.name) != nullptr)
      r.fail(where, "the name '" + node.name + "' is used twice (" + Reader::line_of(item) + ")");
    if (!item["role"]) r.fail(where, "role is required (" + role_list() + ")");
    const auto role_text = r.scalar(item["role"], where + ".role");
    const auto role = parse_role(role_text);
    if (!role) r.fail(where + ".role", "unknown role '" + role_text + "' (" + role_list() + ")");
    node.role = *role;
    d.nodes.push_back(std::move(node));
  }
  return d;
}

Deployment load_deployment(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DeploymentError(file.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_deployment(text.str(), file.string());
}

std::string deployment_yaml(const Deployment& d) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "deployment" << YAML::Value << d.name;
  out << YAML::Key << "domain" << YAML::Value << YAML::Flow << d.domains;
  out << YAML::Key << "protection" << YAML::Value << std::string(to_string(d.protection));
  out << YAML::Key << "validity_days" << YAML::Value << d.validity_days;
  out << YAML::Key << "nodes" << YAML::Value << YAML::BeginSeq;
  for (const auto& node : d.nodes) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << node.name;
    out << YAML::Key << "role" << YAML::Value << std::string(to_string(node.role));
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace sensornet::pki

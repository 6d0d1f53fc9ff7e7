#include "sensornet/config/config_node.hpp"

namespace sensornet::config {
namespace {

// A configuration is a mapping of keys (or empty: every default). A bare scalar or a list
// would otherwise run on the defaults as if it were empty.
YAML::Node checked_top(YAML::Node root, const std::string& source) {
  if (root.IsDefined() && !root.IsNull() && !root.IsMap()) {
    throw ConfigError(source + ": the top level must be a mapping of keys, not a " +
                      (root.IsSequence() ? "list" : "single value") + " (line " +
                      std::to_string(root.Mark().line + 1) + ")");
  }
  return root;
}

// "source: where: what", the top level named as such.
ConfigError located(const std::string& source, const std::string& where, const std::string& what) {
  return ConfigError(source + ": " + (where.empty() ? "(top level)" : where) + ": " + what);
}

}  // namespace

ConfigNode ConfigNode::load_file(const std::filesystem::path& path) {
  auto shared = std::make_shared<Shared>();
  shared->source = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw ConfigError(path.string() + ": cannot open the file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path.string() + ": not valid YAML: " + e.what());
  }
  return ConfigNode(checked_top(root, shared->source), "", shared);
}

ConfigNode ConfigNode::load_string(const std::string& text, const std::string& source_name) {
  auto shared = std::make_shared<Shared>();
  shared->source = source_name;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ": not valid YAML: " + e.what());
  }
  return ConfigNode(checked_top(root, source_name), "", shared);
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  mark(key);
  YAML::Node child = node_.IsMap() && node_[key] ? node_[key] : YAML::Node(YAML::NodeType::Null);
  if (child.IsDefined() && !child.IsNull() && !child.IsMap() && !child.IsSequence()) {
    throw error(key, "must be a mapping or a sequence");
  }
  return ConfigNode(child, child_path(key), shared_);
}

bool ConfigNode::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

ConfigNode ConfigNode::at(std::size_t index) const {
  const std::string p = path_ + "[" + std::to_string(index) + "]";
  shared_->read.insert(p);
  return ConfigNode(node_[index], p, shared_);
}

ConfigError ConfigNode::error(const std::string& key, const std::string& what) const {
  return located(shared_->source, key.empty() ? path_ : child_path(key), what);
}

void ConfigNode::collect_unknown(const YAML::Node& node, const std::string& path,
                                 std::vector<std::string>& out) const {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        throw located(shared_->source, path,
                      std::string("a key must be a plain name, not a ") +
                          (kv.first.IsSequence() ? "list" : "mapping") + " (line " +
                          std::to_string(kv.first.Mark().line + 1) + ", column " +
                          std::to_string(kv.first.Mark().column + 1) + ")");
      }
      const std::string key = kv.first.as<std::string>();
      const std::string p = path.empty() ? key : path + "." + key;
      if (!shared_->read.contains(p)) {
        out.push_back(p);
        continue;
      }
      collect_unknown(kv.second, p, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      if (shared_->read.contains(p)) collect_unknown(node[i], p, out);
    }
  }
}

void ConfigNode::reject_unknown() const {
  std::vector<std::string> unknown;
  collect_unknown(node_, path_, unknown);
  if (!unknown.empty()) {
    std::string all;
    for (const auto& u : unknown) all += (all.empty() ? "" : ", ") + u;
    throw ConfigError(shared_->source + ": unknown key " + all);
  }
}

}  // namespace sensornet::config

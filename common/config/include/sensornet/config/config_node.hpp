#pragma once
// Strict YAML reading for options structs: every value is read through a path-aware
// wrapper, so an error names the file and the key ("sensor.yaml: source.sim.pose:
// expected 3 numbers"), and keys nobody read are reported as unknown.
//
//   auto root = config::ConfigNode::load_file("sensor.yaml");
//   options.node_id = root.get("node_id", options.node_id);
//   options.map.resolution = root["map"].get("resolution", 0.05, config::positive);
//   root.reject_unknown();   // throws naming the first key that was never read

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace sensornet::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A range check: returns an empty string when the value is fine, else what is wrong.
template <class T>
using Check = std::function<std::string(const T&)>;

inline std::string positive(const double& v) { return v > 0 ? "" : "must be > 0"; }
inline std::string non_negative(const double& v) { return v >= 0 ? "" : "must be >= 0"; }
inline Check<double> in_range(double lo, double hi) {
  return [lo, hi](const double& v) {
    return v >= lo && v <= hi
               ? std::string()
               : "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  };
}

class ConfigNode {
 public:
  static ConfigNode load_file(const std::filesystem::path& path);
  static ConfigNode load_string(const std::string& text, const std::string& source_name);

  // The child mapping at `key` (an empty node when absent, so defaults apply).
  ConfigNode operator[](const std::string& key) const;
  bool has(const std::string& key) const;
  bool is_sequence() const { return node_.IsSequence(); }
  std::size_t size() const { return node_.size(); }
  ConfigNode at(std::size_t index) const;  // sequence element

  // The value at `key`, or `fallback` when absent; a wrong type or a failed check
  // throws ConfigError naming the key.
  template <class T>
  T get(const std::string& key, const T& fallback, const Check<T>& check = nullptr) const {
    mark(key);
    if (!node_.IsMap() || !node_[key]) return fallback;
    return convert<T>(node_[key], key, check);
  }
  // Like get(), but the key must be present.
  template <class T>
  T require(const std::string& key, const Check<T>& check = nullptr) const {
    mark(key);
    if (!node_.IsMap() || !node_[key]) throw error(key, "is required");
    return convert<T>(node_[key], key, check);
  }
  // This node's own value (for sequence elements).
  template <class T>
  T as(const Check<T>& check = nullptr) const {
    return convert<T>(node_, "", check);
  }

  // Throws ConfigError naming the first key, anywhere below this node, that no
  // get()/require()/operator[] asked for.
  void reject_unknown() const;

  ConfigError error(const std::string& key, const std::string& what) const;
  const std::string& path() const { return path_; }

 private:
  struct Shared {
    std::string source;
    std::set<std::string> read;  // full paths that were asked for
  };
  ConfigNode(YAML::Node node, std::string path, std::shared_ptr<Shared> shared)
      : node_(std::move(node)), path_(std::move(path)), shared_(std::move(shared)) {}

  std::string child_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  void mark(const std::string& key) const { shared_->read.insert(child_path(key)); }
  void collect_unknown(const YAML::Node& node, const std::string& path,
                       std::vector<std::string>& out) const;

  template <class T>
  T convert(const YAML::Node& value, const std::string& key, const Check<T>& check) const {
    T out{};
    try {
      out = value.as<T>();
    } catch (const YAML::Exception&) {
      throw error(key, "has the wrong type (line " + std::to_string(value.Mark().line + 1) + ")");
    }
    if (check) {
      if (const std::string what = check(out); !what.empty()) throw error(key, what);
    }
    return out;
  }

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<Shared> shared_;
};

}  // namespace sensornet::config

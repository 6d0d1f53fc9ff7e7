#pragma once
// The checks and readers every options parser shares, so that a value is judged, and an
// error worded, the same way in every node's config (each error names the file and key).
//
//   o.model = node.get("model", o.model, config::one_of({"urg04lx", "utm30lx"}));
//   o.world = config::resolve(node.require<std::string>("world", config::not_empty), base);
//   o.pose = config::read_pose(node, "pose", o.pose);   // [x, y, theta]

#include <filesystem>
#include <string>
#include <vector>

#include "sensornet/config/config_node.hpp"
#include "sensornet/messages/common.hpp"

namespace sensornet::config {

// The value must be one of `allowed`: "must be one of a, b, c (is 'x')".
Check<std::string> one_of(std::vector<std::string> allowed);
// The levels setup_logging() takes.
Check<std::string> log_level();
std::string not_empty(const std::string& v);
std::string finite(const double& v);
Check<int> int_range(int lo, int hi);

// `text` as a path: kept when absolute, else taken from `base` (the config file's folder).
std::filesystem::path resolve(const std::string& text, const std::filesystem::path& base);
// The path at `key`, resolved against `base`; empty when the key is absent or "".
std::filesystem::path read_path(const ConfigNode& node, const std::string& key,
                                const std::filesystem::path& base);

// The pose at `key`, [x, y, theta]: three finite numbers, else ConfigError naming the key
// (`who`, e.g. "sensor 's0': ", goes before the complaint). The key must be present.
Pose2D require_pose(const ConfigNode& node, const std::string& key, const std::string& who = "");
// Like require_pose(), but `fallback` when the key is absent.
Pose2D read_pose(const ConfigNode& node, const std::string& key, const Pose2D& fallback,
                 const std::string& who = "");

}  // namespace sensornet::config

#include "sensornet/config/checks.hpp"

#include <cmath>

namespace sensornet::config {
namespace {

Pose2D to_pose(const ConfigNode& node, const std::string& key, const std::vector<double>& v,
               const std::string& who) {
  if (v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
    throw node.error(key, who + "expected [x, y, theta] (three finite numbers)");
  }
  return Pose2D{v[0], v[1], v[2]};
}

}  // namespace

Check<std::string> one_of(std::vector<std::string> allowed) {
  return [allowed = std::move(allowed)](const std::string& v) {
    std::string list;
    for (const auto& a : allowed) {
      if (a == v) return std::string();
      list += (list.empty() ? "" : ", ") + a;
    }
    return "must be one of " + list + " (is '" + v + "')";
  };
}

Check<std::string> log_level() {
  return one_of({"trace", "debug", "info", "warn", "error", "critical", "off"});
}

std::string not_empty(const std::string& v) {
  return v.empty() ? std::string("must not be empty") : std::string();
}

std::string finite(const double& v) {
  return std::isfinite(v) ? std::string() : std::string("must be finite");
}

Check<int> int_range(int lo, int hi) {
  return [lo, hi](const int& v) {
    return v >= lo && v <= hi
               ? std::string()
               : "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  };
}

std::filesystem::path resolve(const std::string& text, const std::filesystem::path& base) {
  const std::filesystem::path p(text);
  return p.is_absolute() ? p : (base / p).lexically_normal();
}

std::filesystem::path read_path(const ConfigNode& node, const std::string& key,
                                const std::filesystem::path& base) {
  const auto text = node.get(key, std::string());
  if (text.empty()) return {};
  return resolve(text, base);
}

Pose2D require_pose(const ConfigNode& node, const std::string& key, const std::string& who) {
  return to_pose(node, key, node.require<std::vector<double>>(key), who);
}

Pose2D read_pose(const ConfigNode& node, const std::string& key, const Pose2D& fallback,
                 const std::string& who) {
  if (!node.has(key)) {
    (void)node.get(key, 0);  // mark as read
    return fallback;
  }
  return to_pose(node, key, node.get(key, std::vector<double>{}), who);
}

}  // namespace sensornet::config

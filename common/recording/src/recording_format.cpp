#include "sensornet/recording/recording_format.hpp"

#include <charconv>
#include <stdexcept>

#include "sensornet/recording/idl_texts.hpp"  // generated from idl/*.idl at configure time
#include "sensornet/dds/topics.hpp"

namespace sensornet::recording {
namespace {

template <class T>
TopicEntry entry(const Topic<T>& t) {
  return {std::string(t.name), dds::TypeTraits<T>::kId, t.qos};
}

// The IDL file that defines each type.
std::string_view idl_file_of(dds::TypeId type) {
  switch (type) {
    case dds::TypeId::kLaserScan: return idl::kLaserScan;
    case dds::TypeId::kOccupancyGrid: return idl::kOccupancyGrid;
    case dds::TypeId::kOdometry: return idl::kOdometry;
    case dds::TypeId::kRobotPose:
    case dds::TypeId::kTrajectory: return idl::kRobotPose;
    case dds::TypeId::kSensorPoseEstimate: return idl::kSensorPoseEstimate;
    case dds::TypeId::kNodeStatus: return idl::kNodeStatus;
    case dds::TypeId::kMotionEvent: return idl::kMotionEvent;
    case dds::TypeId::kRobotGraph: return idl::kRobotGraph;
  }
  throw std::invalid_argument("unknown TypeId");
}

std::string without_includes(std::string_view text) {
  std::string out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size() - 1;
    const std::string_view line = text.substr(pos, end - pos + 1);
    if (!line.starts_with("#include")) out += line;
    pos = end + 1;
  }
  return out;
}

const std::string& require(const std::map<std::string, std::string>& m, const std::string& key) {
  const auto it = m.find(key);
  if (it == m.end()) throw std::invalid_argument("channel metadata has no '" + key + "'");
  return it->second;
}

template <class N>
N parse_number(const std::map<std::string, std::string>& m, const std::string& key) {
  const std::string& v = require(m, key);
  N out{};
  const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (ec != std::errc() || p != v.data() + v.size())
    throw std::invalid_argument("channel metadata '" + key + "': '" + v + "' is not a number");
  return out;
}

}  // namespace

const std::vector<TopicEntry>& system_topics() {
  static const std::vector<TopicEntry> all = {
      entry(topics::kSensorScan),      entry(topics::kSensorMap),  entry(topics::kSensorMotion),
      entry(topics::kRobotOdometry),   entry(topics::kRobotScan),  entry(topics::kRobotPose),
      entry(topics::kRobotTrajectory), entry(topics::kRobotMap),   entry(topics::kRobotGraph),
      entry(topics::kRobotSubmap),     entry(topics::kSensorPose), entry(topics::kGlobalMap),
      entry(topics::kStatus)};
  return all;
}

const TopicEntry* find_system_topic(std::string_view name) {
  for (const auto& t : system_topics())
    if (t.name == name) return &t;
  return nullptr;
}

std::string schema_name(dds::TypeId type) { return std::string(dds::type_name(type)); }

std::string schema_text(dds::TypeId type) {
  return without_includes(idl::kCommon) + "\n" + without_includes(idl_file_of(type));
}

std::optional<dds::TypeId> type_from_schema_name(std::string_view name) {
  for (int i = 0; i <= static_cast<int>(dds::TypeId::kRobotGraph); ++i) {
    const auto id = static_cast<dds::TypeId>(i);
    if (dds::type_name(id) == name) return id;
  }
  return std::nullopt;
}

std::map<std::string, std::string> qos_metadata(dds::QosProfile profile) {
  const dds::QosSettings q = dds::qos_settings(profile);
  char lease[32];
  const auto r = std::to_chars(lease, lease + sizeof(lease), q.liveliness_lease_s);
  return {{"qos_profile", std::string(dds::to_string(profile))},
          {"reliability", q.reliable ? "reliable" : "best_effort"},
          {"durability", q.transient_local ? "transient_local" : "volatile"},
          {"history", "keep_last"},
          {"depth", std::to_string(q.depth)},
          {"liveliness_lease_s", std::string(lease, r.ptr)}};
}

dds::QosSettings qos_from_metadata(const std::map<std::string, std::string>& m) {
  dds::QosSettings q;
  const std::string& rel = require(m, "reliability");
  if (rel != "reliable" && rel != "best_effort")
    throw std::invalid_argument("channel metadata 'reliability': '" + rel +
                                "' (reliable or best_effort)");
  q.reliable = rel == "reliable";
  const std::string& dur = require(m, "durability");
  if (dur != "transient_local" && dur != "volatile")
    throw std::invalid_argument("channel metadata 'durability': '" + dur +
                                "' (transient_local or volatile)");
  q.transient_local = dur == "transient_local";
  if (const auto h = m.find("history"); h != m.end() && h->second != "keep_last")
    throw std::invalid_argument("channel metadata 'history': '" + h->second + "' (keep_last)");
  q.depth = parse_number<int32_t>(m, "depth");
  if (q.depth < 1) throw std::invalid_argument("channel metadata 'depth' must be >= 1");
  q.liveliness_lease_s = parse_number<double>(m, "liveliness_lease_s");
  if (!(q.liveliness_lease_s >= 0.0))
    throw std::invalid_argument("channel metadata 'liveliness_lease_s' must be >= 0");
  return q;
}

bool topic_matches(std::string_view pattern, std::string_view topic) {
  // Iterative glob with one backtrack point: linear in practice.
  std::size_t p = 0, t = 0, star = std::string_view::npos, mark = 0;
  while (t < topic.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == topic[t])) {
      ++p;
      ++t;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = t;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool topic_matches_any(const std::vector<std::string>& patterns, std::string_view topic) {
  if (patterns.empty()) return true;
  for (const auto& p : patterns)
    if (topic_matches(p, topic)) return true;
  return false;
}

}  // namespace sensornet::recording

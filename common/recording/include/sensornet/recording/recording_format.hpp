#pragma once
// How sensornet lays DDS traffic out in MCAP (docs/mcap.md): one schema per type (encoding
// "omgidl", the IDL text with its includes folded in), one channel per topic (encoding
// "cdr": the serialized payload with its encapsulation header, as on the wire), the
// topic's QoS in the channel's metadata. publish_time is the writer's source timestamp,
// log_time the recorder's place for it on the timeline (record::log_time_of). No DDS here: offline
// runs use it too.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sensornet/dds/qos.hpp"
#include "sensornet/dds/type_id.hpp"

namespace sensornet::recording {

inline constexpr std::string_view kSchemaEncoding = "omgidl";
inline constexpr std::string_view kMessageEncoding = "cdr";

// Every topic of the system (sensornet/topics.hpp), for the recorder's filters.
struct TopicEntry {
  std::string name;
  dds::TypeId type;
  dds::QosProfile profile;
};
const std::vector<TopicEntry>& system_topics();
const TopicEntry* find_system_topic(std::string_view name);

// The schema of a type: its name ("sensornet::msg::LaserScan") and a self-contained IDL
// text (Common.idl's definitions first, #include lines dropped), which MCAP viewers parse.
std::string schema_name(dds::TypeId type);
std::string schema_text(dds::TypeId type);
// The type a schema name stands for; nullopt for a name sensornet does not know.
std::optional<dds::TypeId> type_from_schema_name(std::string_view name);

// Channel metadata: "qos_profile", "reliability" (reliable | best_effort), "durability"
// (transient_local | volatile), "history" (keep_last), "depth", "liveliness_lease_s"
// (0: infinite).
std::map<std::string, std::string> qos_metadata(dds::QosProfile profile);
// Reads them back; throws std::invalid_argument naming the key and its value when a key is
// missing or malformed.
dds::QosSettings qos_from_metadata(const std::map<std::string, std::string>& metadata);

// Glob match of a topic name: '*' any run of characters (including '/'), '?' one character.
bool topic_matches(std::string_view pattern, std::string_view topic);
bool topic_matches_any(const std::vector<std::string>& patterns, std::string_view topic);

}  // namespace sensornet::recording

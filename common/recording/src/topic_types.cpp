#include "sensornet/recording/topic_types.hpp"

#include <stdexcept>
#include <string>

#include "sensornet/recording/recording_format.hpp"

namespace sensornet::recording {

void require_system_types(const std::vector<RecordedChannel>& channels) {
  for (const RecordedChannel& c : channels) {
    const TopicEntry* t = find_system_topic(c.topic);
    if (t == nullptr || t->type == c.type) continue;
    throw std::runtime_error(c.file + ": topic '" + c.topic + "' is recorded as " +
                             schema_name(c.type) + "; sensornet sends " + schema_name(t->type) +
                             " on it");
  }
}

}  // namespace sensornet::recording

#pragma once
// A recording's channels against the system's topic table (sensornet/topics.hpp): an offline
// run would otherwise meet, say, scans on the odometry topic only as a failed cast deep in
// its loop.

#include <vector>

#include "sensornet/recording/recording_reader.hpp"

namespace sensornet::recording {

// Throws std::runtime_error naming the file, the topic and both types when a channel of a
// system topic carries another type than the table gives it. Other topics pass.
void require_system_types(const std::vector<RecordedChannel>& channels);

}  // namespace sensornet::recording

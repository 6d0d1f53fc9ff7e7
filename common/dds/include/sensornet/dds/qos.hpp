#pragma once

#include <cstdint>
#include <string_view>

namespace sensornet::dds {

// The kinds of topic sensornet has. Every topic picks one; the QoS of each kind is
// defined once, in qos_settings(), and listed in the README.
enum class QosProfile {
  kSensorData,       // high-rate measurements: losing one is better than waiting
  kLatchedState,     // maps, estimates: late joiners must get the latest per key
  kReliableStream,   // every sample matters, nothing kept for late joiners (the DDS bench)
  kReliableHistory,  // odometry, the scans SLAM runs on, events: every sample matters, and a
                     // reader the writer meets late still gets the last `depth` of them
  kStatus,           // node health: latest per node, writers assert liveliness
};

struct QosSettings {
  bool reliable = false;
  bool transient_local = false;
  int32_t depth = 1;                // keep-last depth per instance
  double liveliness_lease_s = 0.0;  // 0: infinite (no liveliness tracking)
  bool operator==(const QosSettings&) const = default;
};

QosSettings qos_settings(QosProfile profile);
std::string_view to_string(QosProfile profile);

}  // namespace sensornet::dds

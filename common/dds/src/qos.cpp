#include "sensornet/dds/qos.hpp"

namespace sensornet::dds {

QosSettings qos_settings(QosProfile profile) {
  switch (profile) {
    case QosProfile::kSensorData:
      // Best effort: a late scan is worthless, and a lost one is replaced in 25-100 ms.
      return {.reliable = false, .transient_local = false, .depth = 5};
    case QosProfile::kLatchedState:
      // The latest map or estimate per key, delivered to whoever joins later.
      return {.reliable = true, .transient_local = true, .depth = 1};
    case QosProfile::kReliableStream:
      // Odometry increments and motion events are not repeated, so none may be lost.
      return {.reliable = true, .transient_local = false, .depth = 100};
    case QosProfile::kStatus:
      // Published at 1 Hz; a node missing three periods is declared not alive.
      return {.reliable = true, .transient_local = true, .depth = 1, .liveliness_lease_s = 3.0};
  }
  return {};
}

std::string_view to_string(QosProfile profile) {
  switch (profile) {
    case QosProfile::kSensorData: return "sensor-data";
    case QosProfile::kLatchedState: return "latched-state";
    case QosProfile::kReliableStream: return "reliable-stream";
    case QosProfile::kStatus: return "status";
  }
  return "invalid";
}

}  // namespace sensornet::dds

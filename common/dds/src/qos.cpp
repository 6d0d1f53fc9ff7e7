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
    case QosProfile::kReliableHistory:
      // Transient local closes the start-up race by protocol: a reader that discovers the
      // writer after its first samples went out (Cyclone's volatile reader then starts past
      // them, and acknowledges them all the same) asks for them, as does one started late.
      // 200 samples: 2 s of odometry at 100 Hz (4 s at the simulator's 50 Hz, 20 s of
      // 10 Hz scans), far past both vendors' discovery handshake (SPDP reply + SEDP: well
      // under 1 s on a LAN), and at ~8 kB a scan 1.6 MB of writer history.
      return {.reliable = true, .transient_local = true, .depth = 200};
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
    case QosProfile::kReliableHistory: return "reliable-history";
    case QosProfile::kStatus: return "status";
  }
  return "invalid";
}

}  // namespace sensornet::dds

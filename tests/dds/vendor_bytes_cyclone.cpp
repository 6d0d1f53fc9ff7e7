#include <dds/ddsi/ddsi_serdata.h>

#include <stdexcept>
#include <string>

#include "cyclone/convert.hpp"
#include "sensornet/dds/type_id.hpp"
#include "vendor_bytes.hpp"

namespace sensornet::testing {

// Cyclone has no public "serialize this sample" call: a local writer and reader in one
// participant hand over the serialized sample (dds_takecdr) without touching the network.
template <class T>
std::vector<uint8_t> cyclone_bytes(const T& sample, uint32_t domain) {
  using Wire = dds::cyclone::Wire<T>;
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  if (participant < 0) throw std::runtime_error("dds_create_participant failed");
  const std::string name = "cdr_test/" + std::string(dds::TypeTraits<T>::kName.substr(16));
  const dds_entity_t topic =
      dds_create_topic(participant, Wire::descriptor(), name.c_str(), nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  std::vector<uint8_t> bytes;
  if (Wire::write(writer, sample) == DDS_RETCODE_OK) {
    struct ddsi_serdata* data = nullptr;
    dds_sample_info_t info;
    if (dds_takecdr(reader, &data, 1, &info, DDS_ANY_STATE) == 1) {
      bytes.resize(ddsi_serdata_size(data));
      ddsi_serdata_to_ser(data, 0, bytes.size(), bytes.data());
      ddsi_serdata_unref(data);
    }
  }
  dds_delete(participant);
  if (bytes.empty()) throw std::runtime_error("Cyclone handed back no serialized sample");
  return bytes;
}

#define SENSORNET_INSTANTIATE(T) template std::vector<uint8_t> cyclone_bytes<T>(const T&, uint32_t);
SENSORNET_INSTANTIATE(LaserScan)
SENSORNET_INSTANTIATE(OccupancyGrid)
SENSORNET_INSTANTIATE(Odometry)
SENSORNET_INSTANTIATE(RobotPose)
SENSORNET_INSTANTIATE(Trajectory)
SENSORNET_INSTANTIATE(SensorPoseEstimate)
SENSORNET_INSTANTIATE(NodeStatus)
SENSORNET_INSTANTIATE(MotionEvent)
SENSORNET_INSTANTIATE(RobotGraph)

}  // namespace sensornet::testing

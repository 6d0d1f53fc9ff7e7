#include <stdexcept>

#include "fastdds/convert.hpp"
#include "vendor_bytes.hpp"

namespace sensornet::testing {

template <class T>
std::vector<uint8_t> fastdds_bytes(const T& sample) {
  using Wire = dds::fastdds::WireOf<T>;
  typename Wire::Type wire;
  dds::fastdds::to_wire(sample, wire);
  typename Wire::PubSub pubsub;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(pubsub.getSerializedSizeProvider(&wire)());
  if (!pubsub.serialize(&wire, &payload)) throw std::runtime_error("Fast DDS serialize failed");
  return {payload.data, payload.data + payload.length};
}

#define SENSORNET_INSTANTIATE(T) template std::vector<uint8_t> fastdds_bytes<T>(const T&);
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

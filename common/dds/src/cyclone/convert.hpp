#pragma once
// Conversions between application structs (sensornet::X) and the C types idlc
// generates (sensornet_msg_X). Writes build a C view over the application's memory
// (no copies of ranges or cells); reads copy out of the loaned C sample.

#include <dds/dds.h>

#include "LaserScan.h"
#include "MotionEvent.h"
#include "NodeStatus.h"
#include "OccupancyGrid.h"
#include "Odometry.h"
#include "RobotGraph.h"
#include "RobotPose.h"
#include "SensorPoseEstimate.h"
#include "sensornet/messages/messages.hpp"

namespace sensornet::dds::cyclone {

template <class App>
struct Wire;  // kDescriptor, Type, write(), read()

#define SENSORNET_CYCLONE_WIRE(T)                                                           \
  template <>                                                                               \
  struct Wire<T> {                                                                          \
    using Type = sensornet_msg_##T;                                                         \
    static const dds_topic_descriptor_t* descriptor() { return &sensornet_msg_##T##_desc; } \
    static dds_return_t write(dds_entity_t writer, const T& sample);                        \
    static void read(const Type& in, T& out);                                               \
  }

SENSORNET_CYCLONE_WIRE(LaserScan);
SENSORNET_CYCLONE_WIRE(OccupancyGrid);
SENSORNET_CYCLONE_WIRE(Odometry);
SENSORNET_CYCLONE_WIRE(RobotPose);
SENSORNET_CYCLONE_WIRE(Trajectory);
SENSORNET_CYCLONE_WIRE(SensorPoseEstimate);
SENSORNET_CYCLONE_WIRE(NodeStatus);
SENSORNET_CYCLONE_WIRE(MotionEvent);
SENSORNET_CYCLONE_WIRE(RobotGraph);
#undef SENSORNET_CYCLONE_WIRE

}  // namespace sensornet::dds::cyclone

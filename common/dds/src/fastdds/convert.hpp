#pragma once
// Conversions between application structs (sensornet::X) and the types fastddsgen
// generates (sensornet::msg::X). The only place that knows both.

#include "CommonPubSubTypes.h"
#include "LaserScanPubSubTypes.h"
#include "MotionEventPubSubTypes.h"
#include "NodeStatusPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "RobotGraphPubSubTypes.h"
#include "RobotPosePubSubTypes.h"
#include "SensorPoseEstimatePubSubTypes.h"
#include "sensornet/messages/messages.hpp"

namespace sensornet::dds::fastdds {

void to_wire(const LaserScan& in, msg::LaserScan& out);
void to_wire(const OccupancyGrid& in, msg::OccupancyGrid& out);
void to_wire(const Odometry& in, msg::Odometry& out);
void to_wire(const RobotPose& in, msg::RobotPose& out);
void to_wire(const Trajectory& in, msg::Trajectory& out);
void to_wire(const SensorPoseEstimate& in, msg::SensorPoseEstimate& out);
void to_wire(const NodeStatus& in, msg::NodeStatus& out);
void to_wire(const MotionEvent& in, msg::MotionEvent& out);
void to_wire(const RobotGraph& in, msg::RobotGraph& out);

// The large sequences move out of the sample just taken (a 1 MB map is not copied twice).
void from_wire(msg::LaserScan&& in, LaserScan& out);
void from_wire(msg::OccupancyGrid&& in, OccupancyGrid& out);
void from_wire(const msg::Odometry& in, Odometry& out);
void from_wire(const msg::RobotPose& in, RobotPose& out);
void from_wire(const msg::Trajectory& in, Trajectory& out);
void from_wire(const msg::SensorPoseEstimate& in, SensorPoseEstimate& out);
void from_wire(const msg::NodeStatus& in, NodeStatus& out);
void from_wire(const msg::MotionEvent& in, MotionEvent& out);
void from_wire(const msg::RobotGraph& in, RobotGraph& out);

// The generated type and its PubSubType for each application type.
template <class App>
struct WireOf;
#define SENSORNET_FASTDDS_WIRE(T)      \
  template <>                          \
  struct WireOf<T> {                   \
    using Type = msg::T;               \
    using PubSub = msg::T##PubSubType; \
  }
SENSORNET_FASTDDS_WIRE(LaserScan);
SENSORNET_FASTDDS_WIRE(OccupancyGrid);
SENSORNET_FASTDDS_WIRE(Odometry);
SENSORNET_FASTDDS_WIRE(RobotPose);
SENSORNET_FASTDDS_WIRE(Trajectory);
SENSORNET_FASTDDS_WIRE(SensorPoseEstimate);
SENSORNET_FASTDDS_WIRE(NodeStatus);
SENSORNET_FASTDDS_WIRE(MotionEvent);
SENSORNET_FASTDDS_WIRE(RobotGraph);
#undef SENSORNET_FASTDDS_WIRE

}  // namespace sensornet::dds::fastdds

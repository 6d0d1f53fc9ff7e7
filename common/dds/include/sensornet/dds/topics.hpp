#pragma once
// Every topic of the system, with its type and QoS kind: the one place they are
// named. The README's topic table mirrors this file.

#include <string_view>

#include "sensornet/dds/qos.hpp"
#include "sensornet/messages/messages.hpp"

namespace sensornet {

template <class T>
struct Topic {
  using Type = T;
  std::string_view name;
  dds::QosProfile qos;
};

namespace topics {

using dds::QosProfile;

// sensor_node (keyed by sensor_id: one topic for all sensors)
inline constexpr Topic<LaserScan> kSensorScan{"sensornet/sensor/scan", QosProfile::kSensorData};
inline constexpr Topic<OccupancyGrid> kSensorMap{"sensornet/sensor/local_map",
                                                 QosProfile::kLatchedState};
inline constexpr Topic<MotionEvent> kSensorMotion{"sensornet/sensor/motion",
                                                  QosProfile::kReliableHistory};

// robot driver / simulator -> robot_node. FastSLAM places each scan by the odometry around
// it and anchors its map at the first one, so neither may be lost, even to a robot_node that
// discovers the driver after it started (the first scan would land at a later pose).
inline constexpr Topic<Odometry> kRobotOdometry{"sensornet/robot/odom",
                                                QosProfile::kReliableHistory};
inline constexpr Topic<LaserScan> kRobotScan{"sensornet/robot/scan", QosProfile::kReliableHistory};

// robot_node
inline constexpr Topic<RobotPose> kRobotPose{"sensornet/robot/pose", QosProfile::kSensorData};
inline constexpr Topic<Trajectory> kRobotTrajectory{"sensornet/robot/trajectory",
                                                    QosProfile::kLatchedState};
inline constexpr Topic<OccupancyGrid> kRobotMap{"sensornet/robot/map", QosProfile::kLatchedState};
// With the back end on, for map joining in fusion_server: the pose graph after each applied
// optimisation, and each finished submap's grid once (map_id "<robot_id>/submap/<node>", in
// that node's frame). Latched per instance, so a late joiner gets every finished submap.
inline constexpr Topic<RobotGraph> kRobotGraph{"sensornet/robot/graph", QosProfile::kLatchedState};
inline constexpr Topic<OccupancyGrid> kRobotSubmap{"sensornet/robot/submap",
                                                   QosProfile::kLatchedState};

// fusion_server
inline constexpr Topic<SensorPoseEstimate> kSensorPose{"sensornet/fusion/sensor_pose",
                                                       QosProfile::kLatchedState};
inline constexpr Topic<OccupancyGrid> kGlobalMap{"sensornet/fusion/global_map",
                                                 QosProfile::kLatchedState};

// every node
inline constexpr Topic<NodeStatus> kStatus{"sensornet/status", QosProfile::kStatus};

}  // namespace topics
}  // namespace sensornet

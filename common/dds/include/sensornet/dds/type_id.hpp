#pragma once

#include <stdexcept>
#include <string_view>

#include "sensornet/messages/messages.hpp"

namespace sensornet::dds {

// Every topic type the DDS layer carries. Backends dispatch on it, because a
// virtual interface cannot be templated on the application type.
enum class TypeId {
  kLaserScan,
  kOccupancyGrid,
  kOdometry,
  kRobotPose,
  kTrajectory,
  kSensorPoseEstimate,
  kNodeStatus,
  kMotionEvent,
  kRobotGraph,
};

template <class T>
struct TypeTraits;  // id and registered (wire) type name of each topic type

#define SENSORNET_DDS_TYPE(T, wire_name)                 \
  template <>                                            \
  struct TypeTraits<T> {                                 \
    static constexpr TypeId kId = TypeId::k##T;          \
    static constexpr std::string_view kName = wire_name; \
  }

SENSORNET_DDS_TYPE(LaserScan, "sensornet::msg::LaserScan");
SENSORNET_DDS_TYPE(OccupancyGrid, "sensornet::msg::OccupancyGrid");
SENSORNET_DDS_TYPE(Odometry, "sensornet::msg::Odometry");
SENSORNET_DDS_TYPE(RobotPose, "sensornet::msg::RobotPose");
SENSORNET_DDS_TYPE(Trajectory, "sensornet::msg::Trajectory");
SENSORNET_DDS_TYPE(SensorPoseEstimate, "sensornet::msg::SensorPoseEstimate");
SENSORNET_DDS_TYPE(NodeStatus, "sensornet::msg::NodeStatus");
SENSORNET_DDS_TYPE(MotionEvent, "sensornet::msg::MotionEvent");
SENSORNET_DDS_TYPE(RobotGraph, "sensornet::msg::RobotGraph");

#undef SENSORNET_DDS_TYPE

std::string_view type_name(TypeId id);

// Calls f.template operator()<T>() with the application type T of `id`.
template <class F>
decltype(auto) visit_type(TypeId id, F&& f) {
  switch (id) {
    case TypeId::kLaserScan: return f.template operator()<LaserScan>();
    case TypeId::kOccupancyGrid: return f.template operator()<OccupancyGrid>();
    case TypeId::kOdometry: return f.template operator()<Odometry>();
    case TypeId::kRobotPose: return f.template operator()<RobotPose>();
    case TypeId::kTrajectory: return f.template operator()<Trajectory>();
    case TypeId::kSensorPoseEstimate: return f.template operator()<SensorPoseEstimate>();
    case TypeId::kNodeStatus: return f.template operator()<NodeStatus>();
    case TypeId::kMotionEvent: return f.template operator()<MotionEvent>();
    case TypeId::kRobotGraph: return f.template operator()<RobotGraph>();
  }
  throw std::invalid_argument("unknown TypeId");
}

}  // namespace sensornet::dds

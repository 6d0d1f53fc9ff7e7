#pragma once
// sensornet's messages as ROS 2 message bytes (ros_cdr.hpp) of the types in ros_schemas.hpp,
// the conversions of docs/foxglove.md: planar poses become 3D ones at z = 0 turned about z.

#include <cstdint>
#include <string>
#include <vector>

#include "sensornet/messages/messages.hpp"

namespace sensornet::viz {

// A transform parent -> child at `stamp` (tf2_msgs/TFMessage holds a list of them).
struct FrameTransform {
  Time stamp;
  std::string parent;
  std::string child;
  Pose2D pose;  // the child frame's pose in the parent frame
};

// State colours of the scene and the label text, shared with the browser page.
struct Rgba {
  double r, g, b, a;
};
Rgba state_colour(RegistrationState state);

std::vector<uint8_t> occupancy_grid(const OccupancyGrid& m);
std::vector<uint8_t> laser_scan(const LaserScan& m);
std::vector<uint8_t> path(const Trajectory& m);
std::vector<uint8_t> pose_with_covariance(const SensorPoseEstimate& m);
// nav_msgs/Odometry: the pose in the odometry's frame, `child_frame` the robot's base.
std::vector<uint8_t> odometry(const Odometry& m, const std::string& child_frame);
std::vector<uint8_t> tf_message(const std::vector<FrameTransform>& transforms);
// One entity per estimate: an arrow at its pose (none for an unregistered sensor, whose pose
// means nothing) and a label "<id> <state>", coloured by state.
std::vector<uint8_t> scene_update(const std::vector<SensorPoseEstimate>& estimates);

}  // namespace sensornet::viz

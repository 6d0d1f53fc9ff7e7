#pragma once
// Every application-side topic type (mirrors of idl/*.idl).

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/laser_scan.hpp"
#include "sensornet/messages/motion_event.hpp"
#include "sensornet/messages/node_status.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/messages/odometry.hpp"
#include "sensornet/messages/robot_graph.hpp"
#include "sensornet/messages/robot_pose.hpp"
#include "sensornet/messages/sensor_pose_estimate.hpp"

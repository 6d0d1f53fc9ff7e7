#include "sensornet/viz/viz_converter.hpp"

#include <utility>

#include "sensornet/dds/topics.hpp"
#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::viz {
namespace {

VizMessage message(std::string topic, const RosSchema& schema, std::vector<uint8_t> bytes) {
  return {std::move(topic), &schema, std::move(bytes)};
}

std::string sensor_topic(const std::string& id, std::string_view what) {
  return "/sensors/" + id + "/" + std::string(what);
}

// At 50 Hz, 5 s: a robot pose lags its odometry by a scan's processing, well under that.
constexpr std::size_t kOdometryHeld = 256;

}  // namespace

VizConverter::VizConverter(VizConverterOptions options) : options_(std::move(options)) {}

void VizConverter::static_frame(const Time& stamp, const std::string& parent,
                                const std::string& frame, std::vector<VizMessage>& out) {
  if (frame.empty() || frame == parent || !static_frames_.insert(frame).second) return;
  // Identity: the lidar's mounting is robot_node's configuration, not on the wire.
  out.push_back(
      message("/tf_static", tf_message_schema(), tf_message({{stamp, parent, frame, Pose2D{}}})));
}

std::vector<VizMessage> VizConverter::on(std::string_view topic, const OccupancyGrid& m) {
  std::vector<VizMessage> out;
  if (topic == topics::kSensorMap.name) {
    out.push_back(
        message(sensor_topic(m.map_id, "local_map"), occupancy_grid_schema(), occupancy_grid(m)));
  } else if (topic == topics::kRobotMap.name) {
    out.push_back(message("/robot/map", occupancy_grid_schema(), occupancy_grid(m)));
  } else if (topic == topics::kGlobalMap.name) {
    out.push_back(message("/map", occupancy_grid_schema(), occupancy_grid(m)));
  }
  return out;
}

std::vector<VizMessage> VizConverter::on(std::string_view topic, const LaserScan& m) {
  std::vector<VizMessage> out;
  if (topic == topics::kRobotScan.name) {
    static_frame(m.header.stamp, options_.base_frame, m.header.frame_id, out);
    out.push_back(message("/robot/scan", laser_scan_schema(), laser_scan(m)));
  } else if (topic == topics::kSensorScan.name) {
    static_frame(m.header.stamp, m.sensor_id, m.header.frame_id, out);
    out.push_back(message(sensor_topic(m.sensor_id, "scan"), laser_scan_schema(), laser_scan(m)));
  }
  return out;
}

std::vector<VizMessage> VizConverter::on(std::string_view topic, const Trajectory& m) {
  if (topic != topics::kRobotTrajectory.name) return {};
  Trajectory t = m;
  if (t.header.frame_id.empty()) t.header.frame_id = options_.map_frame;
  return {message("/robot/path", path_schema(), path(t))};
}

std::vector<VizMessage> VizConverter::on(std::string_view topic, const SensorPoseEstimate& m) {
  if (topic != topics::kSensorPose.name) return {};
  std::vector<VizMessage> out;
  out.push_back(message("/sensors/scene", scene_update_schema(), scene_update({m})));
  if (m.state == RegistrationState::kUnregistered) return out;  // its pose means nothing
  out.push_back(message(sensor_topic(m.sensor_id, "pose"), pose_with_covariance_stamped_schema(),
                        pose_with_covariance(m)));
  // Only a lock puts the sensor's frame (its scans, its local map) somewhere in the map.
  if (m.state == RegistrationState::kLocked) {
    out.push_back(
        message("/tf", tf_message_schema(),
                tf_message({{m.header.stamp, options_.map_frame, m.sensor_id, m.pose.pose}})));
  }
  return out;
}

std::vector<VizMessage> VizConverter::on(std::string_view topic, const RobotPose& m) {
  if (topic != topics::kRobotPose.name) return {};
  std::vector<FrameTransform> tf;
  if (!odometry_.empty()) {
    // map -> odom such that map -> odom -> base_link is the robot's pose, with the odometry
    // of the pose's time: the newest not after it (the oldest held if all are).
    const int64_t t = m.header.stamp.nanoseconds();
    auto at = odometry_.begin();
    for (auto it = odometry_.begin(); it != odometry_.end(); ++it)
      if (it->header.stamp.nanoseconds() <= t) at = it;
    const std::string& odom =
        at->header.frame_id.empty() ? options_.odom_frame : at->header.frame_id;
    tf.push_back({m.header.stamp, options_.map_frame, odom,
                  geometry::compose(m.pose.pose, geometry::inverse(at->pose.pose))});
  } else {
    // No odometry recorded: odom stands at map's origin and carries the robot itself.
    tf.push_back({m.header.stamp, options_.map_frame, options_.odom_frame, Pose2D{}});
    tf.push_back({m.header.stamp, options_.odom_frame, options_.base_frame, m.pose.pose});
  }
  return {message("/tf", tf_message_schema(), tf_message(tf))};
}

std::vector<VizMessage> VizConverter::on(std::string_view topic, const Odometry& m) {
  if (topic != topics::kRobotOdometry.name) return {};
  odometry_.push_back(m);
  if (odometry_.size() > kOdometryHeld) odometry_.pop_front();
  const std::string& odom = m.header.frame_id.empty() ? options_.odom_frame : m.header.frame_id;
  return {message("/tf", tf_message_schema(),
                  tf_message({{m.header.stamp, odom, options_.base_frame, m.pose.pose}}))};
}

}  // namespace sensornet::viz

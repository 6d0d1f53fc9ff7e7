#include "sensornet/viz/ros_messages.hpp"

#include <array>
#include <cmath>

#include "sensornet/viz/ros_cdr.hpp"

namespace sensornet::viz {
namespace {

void time(CdrWriter& w, const Time& t) {
  w.i32(t.sec);
  w.u32(t.nanosec);
}

void header(CdrWriter& w, const Time& stamp, const std::string& frame) {
  time(w, stamp);
  w.string(frame);
}

void pose(CdrWriter& w, const Pose2D& p, double z = 0.0) {
  w.f64(p.x);
  w.f64(p.y);
  w.f64(z);
  // A turn of theta about z.
  w.f64(0.0);
  w.f64(0.0);
  w.f64(std::sin(0.5 * p.theta));
  w.f64(std::cos(0.5 * p.theta));
}

// A planar covariance over (x, y, theta) as ROS's 6x6 over (x, y, z, roll, pitch, yaw): rows
// and columns 0, 1, 5; the rest zero.
void covariance6(CdrWriter& w, const std::array<double, 9>& planar) {
  constexpr std::size_t kRos[3] = {0, 1, 5};
  double c[36] = {};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) c[kRos[i] * 6 + kRos[j]] = planar[i * 3 + j];
  for (const double v : c) w.f64(v);
}

void colour(CdrWriter& w, const Rgba& c) {
  w.f64(c.r);
  w.f64(c.g);
  w.f64(c.b);
  w.f64(c.a);
}

}  // namespace

Rgba state_colour(RegistrationState state) {
  switch (state) {
    case RegistrationState::kLocked: return {0.20, 0.75, 0.30, 1.0};
    case RegistrationState::kSearching: return {1.00, 0.70, 0.10, 1.0};
    case RegistrationState::kDisplaced: return {0.90, 0.15, 0.15, 1.0};
    case RegistrationState::kUnregistered: break;
  }
  return {0.60, 0.60, 0.60, 1.0};
}

std::vector<uint8_t> occupancy_grid(const OccupancyGrid& m) {
  CdrWriter w;
  header(w, m.header.stamp, m.header.frame_id);
  time(w, m.header.stamp);  // map_load_time
  w.f32(static_cast<float>(m.resolution));
  w.u32(m.width);
  w.u32(m.height);
  pose(w, m.origin);
  w.i8s(m.data);
  return w.take();
}

std::vector<uint8_t> laser_scan(const LaserScan& m) {
  CdrWriter w;
  header(w, m.header.stamp, m.header.frame_id);
  const std::size_t n = m.ranges.size();
  w.f32(m.angle_min);
  w.f32(n == 0 ? m.angle_min
               : m.angle_min + static_cast<float>(n - 1) * m.angle_increment);  // angle_max
  w.f32(m.angle_increment);
  w.f32(m.time_increment);
  w.f32(m.scan_time);
  w.f32(m.range_min);
  w.f32(m.range_max);
  w.f32s(m.ranges);
  w.f32s(m.intensities);
  return w.take();
}

std::vector<uint8_t> path(const Trajectory& m) {
  CdrWriter w;
  header(w, m.header.stamp, m.header.frame_id);
  w.count(m.poses.size());
  for (const TimedPose2D& p : m.poses) {
    header(w, p.stamp, m.header.frame_id);
    pose(w, p.pose);
  }
  return w.take();
}

std::vector<uint8_t> pose_with_covariance(const SensorPoseEstimate& m) {
  CdrWriter w;
  header(w, m.header.stamp, "map");
  pose(w, m.pose.pose);
  covariance6(w, m.pose.covariance);
  return w.take();
}

std::vector<uint8_t> odometry(const Odometry& m, const std::string& child_frame) {
  CdrWriter w;
  header(w, m.header.stamp, m.header.frame_id);
  w.string(child_frame);
  pose(w, m.pose.pose);
  covariance6(w, m.pose.covariance);
  // The twist is in the child frame, as ROS has it: forward, sideways, turn.
  w.f64(m.twist.vx);
  w.f64(m.twist.vy);
  w.f64(0.0);
  w.f64(0.0);
  w.f64(0.0);
  w.f64(m.twist.omega);
  covariance6(w, {});  // sensornet's odometry carries none for its twist
  return w.take();
}

std::vector<uint8_t> tf_message(const std::vector<FrameTransform>& transforms) {
  CdrWriter w;
  w.count(transforms.size());
  for (const FrameTransform& t : transforms) {
    header(w, t.stamp, t.parent);
    w.string(t.child);
    pose(w, t.pose);  // Transform: translation (Vector3) and rotation, laid out as a Pose
  }
  return w.take();
}

std::vector<uint8_t> scene_update(const std::vector<SensorPoseEstimate>& estimates) {
  CdrWriter w;
  w.count(0);  // deletions
  w.count(estimates.size());
  for (const SensorPoseEstimate& e : estimates) {
    const std::string state(to_string(e.state));
    const Rgba c = state_colour(e.state);
    time(w, e.header.stamp);
    w.string("map");
    w.string(e.sensor_id);
    w.i32(0);  // lifetime: until replaced
    w.u32(0);
    w.boolean(false);  // frame_locked
    const std::pair<std::string, std::string> metadata[] = {
        {"state", state}, {"reason", e.reason}, {"fit_score", std::to_string(e.fit_score)}};
    w.count(std::size(metadata));
    for (const auto& [k, v] : metadata) {
      w.string(k);
      w.string(v);
    }
    const bool placed = e.state != RegistrationState::kUnregistered;
    w.count(placed ? 1 : 0);  // arrows
    if (placed) {
      pose(w, e.pose.pose);
      w.f64(0.3);   // shaft length: an arrow of 0.4 m, about a sensor's size on a map
      w.f64(0.04);  // shaft diameter
      w.f64(0.1);   // head length
      w.f64(0.1);   // head diameter
      colour(w, c);
    }
    for (int k = 0; k < 5; ++k) w.count(0);  // cubes, spheres, cylinders, lines, triangles
    w.count(1);                              // texts
    pose(w, placed ? e.pose.pose : Pose2D{}, 0.3);
    w.boolean(true);  // billboard
    w.f64(14.0);      // font size, in screen pixels
    w.boolean(true);  // scale_invariant
    colour(w, c);
    w.string(e.sensor_id + " " + state);
    w.count(0);  // models
  }
  return w.take();
}

}  // namespace sensornet::viz

#include "convert.hpp"

#include <vector>

namespace sensornet::dds::cyclone {
namespace {

// A C string view of a std::string; Cyclone only reads it while writing.
char* view(const std::string& s) { return const_cast<char*>(s.c_str()); }

// A C sequence view of a vector; _release = false: Cyclone must not free it.
template <class Seq, class T>
Seq view(const std::vector<T>& v) {
  Seq seq{};
  seq._maximum = seq._length = static_cast<uint32_t>(v.size());
  seq._buffer = const_cast<T*>(v.data());
  seq._release = false;
  return seq;
}

template <class T, class Seq>
std::vector<T> copy(const Seq& seq) {
  return std::vector<T>(seq._buffer, seq._buffer + seq._length);
}

std::string str(const char* s) { return s == nullptr ? std::string() : std::string(s); }

sensornet_msg_Time wire(const Time& t) { return {t.sec, t.nanosec}; }
Time app(const sensornet_msg_Time& w) { return {w.sec, w.nanosec}; }

sensornet_msg_Header wire(const Header& h) { return {wire(h.stamp), view(h.frame_id)}; }
Header app(const sensornet_msg_Header& w) { return {app(w.stamp), str(w.frame_id)}; }

sensornet_msg_Point2D wire(const Point2D& p) { return {p.x, p.y}; }
Point2D app(const sensornet_msg_Point2D& w) { return {w.x, w.y}; }

sensornet_msg_Pose2D wire(const Pose2D& p) { return {p.x, p.y, p.theta}; }
Pose2D app(const sensornet_msg_Pose2D& w) { return {w.x, w.y, w.theta}; }

sensornet_msg_Pose2DWithCovariance wire(const Pose2DWithCovariance& p) {
  sensornet_msg_Pose2DWithCovariance w{};
  w.pose = wire(p.pose);
  for (std::size_t i = 0; i < 9; ++i) w.covariance[i] = p.covariance[i];
  return w;
}
Pose2DWithCovariance app(const sensornet_msg_Pose2DWithCovariance& w) {
  Pose2DWithCovariance p;
  p.pose = app(w.pose);
  for (std::size_t i = 0; i < 9; ++i) p.covariance[i] = w.covariance[i];
  return p;
}

sensornet_msg_Twist2D wire(const Twist2D& t) { return {t.vx, t.vy, t.omega}; }
Twist2D app(const sensornet_msg_Twist2D& w) { return {w.vx, w.vy, w.omega}; }

}  // namespace

dds_return_t Wire<LaserScan>::write(dds_entity_t writer, const LaserScan& s) {
  Type w{};
  w.header = wire(s.header);
  w.sensor_id = view(s.sensor_id);
  w.angle_min = s.angle_min;
  w.angle_increment = s.angle_increment;
  w.time_increment = s.time_increment;
  w.scan_time = s.scan_time;
  w.range_min = s.range_min;
  w.range_max = s.range_max;
  w.ranges = view<dds_sequence_float>(s.ranges);
  w.intensities = view<dds_sequence_float>(s.intensities);
  return dds_write(writer, &w);
}

void Wire<LaserScan>::read(const Type& w, LaserScan& s) {
  s.header = app(w.header);
  s.sensor_id = str(w.sensor_id);
  s.angle_min = w.angle_min;
  s.angle_increment = w.angle_increment;
  s.time_increment = w.time_increment;
  s.scan_time = w.scan_time;
  s.range_min = w.range_min;
  s.range_max = w.range_max;
  s.ranges = copy<float>(w.ranges);
  s.intensities = copy<float>(w.intensities);
}

dds_return_t Wire<OccupancyGrid>::write(dds_entity_t writer, const OccupancyGrid& s) {
  Type w{};
  w.header = wire(s.header);
  w.map_id = view(s.map_id);
  w.resolution = s.resolution;
  w.width = s.width;
  w.height = s.height;
  w.origin = wire(s.origin);
  w.data = view<dds_sequence_int8>(s.data);
  return dds_write(writer, &w);
}

void Wire<OccupancyGrid>::read(const Type& w, OccupancyGrid& s) {
  s.header = app(w.header);
  s.map_id = str(w.map_id);
  s.resolution = w.resolution;
  s.width = w.width;
  s.height = w.height;
  s.origin = app(w.origin);
  s.data = copy<int8_t>(w.data);
}

dds_return_t Wire<Odometry>::write(dds_entity_t writer, const Odometry& s) {
  Type w{};
  w.header = wire(s.header);
  w.robot_id = view(s.robot_id);
  w.pose = wire(s.pose);
  w.twist = wire(s.twist);
  return dds_write(writer, &w);
}

void Wire<Odometry>::read(const Type& w, Odometry& s) {
  s.header = app(w.header);
  s.robot_id = str(w.robot_id);
  s.pose = app(w.pose);
  s.twist = app(w.twist);
}

dds_return_t Wire<RobotPose>::write(dds_entity_t writer, const RobotPose& s) {
  Type w{};
  w.header = wire(s.header);
  w.robot_id = view(s.robot_id);
  w.pose = wire(s.pose);
  return dds_write(writer, &w);
}

void Wire<RobotPose>::read(const Type& w, RobotPose& s) {
  s.header = app(w.header);
  s.robot_id = str(w.robot_id);
  s.pose = app(w.pose);
}

dds_return_t Wire<Trajectory>::write(dds_entity_t writer, const Trajectory& s) {
  std::vector<sensornet_msg_TimedPose2D> poses;
  poses.reserve(s.poses.size());
  for (const auto& p : s.poses) poses.push_back({wire(p.stamp), wire(p.pose)});
  Type w{};
  w.header = wire(s.header);
  w.robot_id = view(s.robot_id);
  w.poses = view<dds_sequence_sensornet_msg_TimedPose2D>(poses);
  return dds_write(writer, &w);
}

void Wire<Trajectory>::read(const Type& w, Trajectory& s) {
  s.header = app(w.header);
  s.robot_id = str(w.robot_id);
  s.poses.clear();
  s.poses.reserve(w.poses._length);
  for (uint32_t i = 0; i < w.poses._length; ++i) {
    s.poses.push_back({app(w.poses._buffer[i].stamp), app(w.poses._buffer[i].pose)});
  }
}

dds_return_t Wire<SensorPoseEstimate>::write(dds_entity_t writer, const SensorPoseEstimate& s) {
  Type w{};
  w.header = wire(s.header);
  w.sensor_id = view(s.sensor_id);
  w.pose = wire(s.pose);
  w.fit_score = s.fit_score;
  w.overlap = s.overlap;
  w.state = static_cast<sensornet_msg_RegistrationState>(s.state);
  w.reason = view(s.reason);
  return dds_write(writer, &w);
}

void Wire<SensorPoseEstimate>::read(const Type& w, SensorPoseEstimate& s) {
  s.header = app(w.header);
  s.sensor_id = str(w.sensor_id);
  s.pose = app(w.pose);
  s.fit_score = w.fit_score;
  s.overlap = w.overlap;
  s.state = static_cast<RegistrationState>(w.state);
  s.reason = str(w.reason);
}

dds_return_t Wire<NodeStatus>::write(dds_entity_t writer, const NodeStatus& s) {
  std::vector<sensornet_msg_Counter> counters;
  counters.reserve(s.counters.size());
  for (const auto& c : s.counters) counters.push_back({view(c.name), c.value});
  Type w{};
  w.header = wire(s.header);
  w.node_id = view(s.node_id);
  w.role = view(s.role);
  w.version = view(s.version);
  w.vendor = view(s.vendor);
  w.uptime_s = s.uptime_s;
  w.health = static_cast<sensornet_msg_HealthLevel>(s.health);
  w.counters = view<dds_sequence_sensornet_msg_Counter>(counters);
  w.last_error = view(s.last_error);
  return dds_write(writer, &w);
}

void Wire<NodeStatus>::read(const Type& w, NodeStatus& s) {
  s.header = app(w.header);
  s.node_id = str(w.node_id);
  s.role = str(w.role);
  s.version = str(w.version);
  s.vendor = str(w.vendor);
  s.uptime_s = w.uptime_s;
  s.health = static_cast<HealthLevel>(w.health);
  s.counters.clear();
  s.counters.reserve(w.counters._length);
  for (uint32_t i = 0; i < w.counters._length; ++i) {
    s.counters.push_back({str(w.counters._buffer[i].name), w.counters._buffer[i].value});
  }
  s.last_error = str(w.last_error);
}

dds_return_t Wire<MotionEvent>::write(dds_entity_t writer, const MotionEvent& s) {
  std::vector<sensornet_msg_Point2D> points;
  points.reserve(s.points.size());
  for (const auto& p : s.points) points.push_back(wire(p));
  Type w{};
  w.header = wire(s.header);
  w.sensor_id = view(s.sensor_id);
  w.point_count = s.point_count;
  w.region_min = wire(s.region_min);
  w.region_max = wire(s.region_max);
  w.centroid = wire(s.centroid);
  w.points = view<dds_sequence_sensornet_msg_Point2D>(points);
  return dds_write(writer, &w);
}

void Wire<MotionEvent>::read(const Type& w, MotionEvent& s) {
  s.header = app(w.header);
  s.sensor_id = str(w.sensor_id);
  s.point_count = w.point_count;
  s.region_min = app(w.region_min);
  s.region_max = app(w.region_max);
  s.centroid = app(w.centroid);
  s.points.clear();
  s.points.reserve(w.points._length);
  for (uint32_t i = 0; i < w.points._length; ++i) s.points.push_back(app(w.points._buffer[i]));
}

dds_return_t Wire<RobotGraph>::write(dds_entity_t writer, const RobotGraph& s) {
  std::vector<sensornet_msg_GraphNode> nodes;
  nodes.reserve(s.nodes.size());
  for (const auto& n : s.nodes) nodes.push_back({wire(n.pose), n.kind, n.fixed});
  std::vector<sensornet_msg_GraphEdge> edges(s.edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const GraphEdge& e = s.edges[i];
    sensornet_msg_GraphEdge& w = edges[i];
    w.from = e.from;
    w.to = e.to;
    w.measured = wire(e.measured);
    for (std::size_t k = 0; k < 9; ++k) w.information[k] = e.information[k];
    w.loss = e.loss;
    w.loss_scale = e.loss_scale;
    w.active = e.active;
  }
  Type w{};
  w.header = wire(s.header);
  w.robot_id = view(s.robot_id);
  w.revision = s.revision;
  w.nodes = view<dds_sequence_sensornet_msg_GraphNode>(nodes);
  w.edges = view<dds_sequence_sensornet_msg_GraphEdge>(edges);
  w.submap_nodes = view<dds_sequence_uint32>(s.submap_nodes);
  return dds_write(writer, &w);
}

void Wire<RobotGraph>::read(const Type& w, RobotGraph& s) {
  s.header = app(w.header);
  s.robot_id = str(w.robot_id);
  s.revision = w.revision;
  s.nodes.clear();
  s.nodes.reserve(w.nodes._length);
  for (uint32_t i = 0; i < w.nodes._length; ++i) {
    const sensornet_msg_GraphNode& n = w.nodes._buffer[i];
    s.nodes.push_back({app(n.pose), n.kind, n.fixed});
  }
  s.edges.clear();
  s.edges.reserve(w.edges._length);
  for (uint32_t i = 0; i < w.edges._length; ++i) {
    const sensornet_msg_GraphEdge& e = w.edges._buffer[i];
    GraphEdge& out = s.edges.emplace_back();
    out.from = e.from;
    out.to = e.to;
    out.measured = app(e.measured);
    for (std::size_t k = 0; k < 9; ++k) out.information[k] = e.information[k];
    out.loss = e.loss;
    out.loss_scale = e.loss_scale;
    out.active = e.active;
  }
  s.submap_nodes = copy<uint32_t>(w.submap_nodes);
}

}  // namespace sensornet::dds::cyclone

#include "convert.hpp"

#include <utility>

namespace sensornet::dds::fastdds {
namespace {

msg::Time wire(const Time& t) {
  msg::Time w;
  w.sec(t.sec);
  w.nanosec(t.nanosec);
  return w;
}
Time app(const msg::Time& w) { return Time{w.sec(), w.nanosec()}; }

msg::Header wire(const Header& h) {
  msg::Header w;
  w.stamp(wire(h.stamp));
  w.frame_id(h.frame_id);
  return w;
}
Header app(const msg::Header& w) { return Header{app(w.stamp()), w.frame_id()}; }

msg::Point2D wire(const Point2D& p) {
  msg::Point2D w;
  w.x(p.x);
  w.y(p.y);
  return w;
}
Point2D app(const msg::Point2D& w) { return Point2D{w.x(), w.y()}; }

msg::Pose2D wire(const Pose2D& p) {
  msg::Pose2D w;
  w.x(p.x);
  w.y(p.y);
  w.theta(p.theta);
  return w;
}
Pose2D app(const msg::Pose2D& w) { return Pose2D{w.x(), w.y(), w.theta()}; }

msg::Pose2DWithCovariance wire(const Pose2DWithCovariance& p) {
  msg::Pose2DWithCovariance w;
  w.pose(wire(p.pose));
  w.covariance(p.covariance);
  return w;
}
Pose2DWithCovariance app(const msg::Pose2DWithCovariance& w) {
  return Pose2DWithCovariance{app(w.pose()), w.covariance()};
}

msg::Twist2D wire(const Twist2D& t) {
  msg::Twist2D w;
  w.vx(t.vx);
  w.vy(t.vy);
  w.omega(t.omega);
  return w;
}
Twist2D app(const msg::Twist2D& w) { return Twist2D{w.vx(), w.vy(), w.omega()}; }

}  // namespace

void to_wire(const LaserScan& in, msg::LaserScan& out) {
  out.header(wire(in.header));
  out.sensor_id(in.sensor_id);
  out.angle_min(in.angle_min);
  out.angle_increment(in.angle_increment);
  out.time_increment(in.time_increment);
  out.scan_time(in.scan_time);
  out.range_min(in.range_min);
  out.range_max(in.range_max);
  out.ranges(in.ranges);
  out.intensities(in.intensities);
}

void from_wire(msg::LaserScan&& in, LaserScan& out) {
  out.header = app(in.header());
  out.sensor_id = in.sensor_id();
  out.angle_min = in.angle_min();
  out.angle_increment = in.angle_increment();
  out.time_increment = in.time_increment();
  out.scan_time = in.scan_time();
  out.range_min = in.range_min();
  out.range_max = in.range_max();
  out.ranges = std::move(in.ranges());
  out.intensities = std::move(in.intensities());
}

void to_wire(const OccupancyGrid& in, msg::OccupancyGrid& out) {
  out.header(wire(in.header));
  out.map_id(in.map_id);
  out.resolution(in.resolution);
  out.width(in.width);
  out.height(in.height);
  out.origin(wire(in.origin));
  out.data(in.data);
}

void from_wire(msg::OccupancyGrid&& in, OccupancyGrid& out) {
  out.header = app(in.header());
  out.map_id = in.map_id();
  out.resolution = in.resolution();
  out.width = in.width();
  out.height = in.height();
  out.origin = app(in.origin());
  out.data = std::move(in.data());
}

void to_wire(const Odometry& in, msg::Odometry& out) {
  out.header(wire(in.header));
  out.robot_id(in.robot_id);
  out.pose(wire(in.pose));
  out.twist(wire(in.twist));
}

void from_wire(const msg::Odometry& in, Odometry& out) {
  out.header = app(in.header());
  out.robot_id = in.robot_id();
  out.pose = app(in.pose());
  out.twist = app(in.twist());
}

void to_wire(const RobotPose& in, msg::RobotPose& out) {
  out.header(wire(in.header));
  out.robot_id(in.robot_id);
  out.pose(wire(in.pose));
}

void from_wire(const msg::RobotPose& in, RobotPose& out) {
  out.header = app(in.header());
  out.robot_id = in.robot_id();
  out.pose = app(in.pose());
}

void to_wire(const Trajectory& in, msg::Trajectory& out) {
  out.header(wire(in.header));
  out.robot_id(in.robot_id);
  std::vector<msg::TimedPose2D> poses(in.poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    poses[i].stamp(wire(in.poses[i].stamp));
    poses[i].pose(wire(in.poses[i].pose));
  }
  out.poses(std::move(poses));
}

void from_wire(const msg::Trajectory& in, Trajectory& out) {
  out.header = app(in.header());
  out.robot_id = in.robot_id();
  out.poses.clear();
  out.poses.reserve(in.poses().size());
  for (const auto& p : in.poses()) out.poses.push_back(TimedPose2D{app(p.stamp()), app(p.pose())});
}

void to_wire(const SensorPoseEstimate& in, msg::SensorPoseEstimate& out) {
  out.header(wire(in.header));
  out.sensor_id(in.sensor_id);
  out.pose(wire(in.pose));
  out.fit_score(in.fit_score);
  out.overlap(in.overlap);
  out.state(static_cast<msg::RegistrationState>(in.state));
  out.reason(in.reason);
}

void from_wire(const msg::SensorPoseEstimate& in, SensorPoseEstimate& out) {
  out.header = app(in.header());
  out.sensor_id = in.sensor_id();
  out.pose = app(in.pose());
  out.fit_score = in.fit_score();
  out.overlap = in.overlap();
  out.state = static_cast<RegistrationState>(in.state());
  out.reason = in.reason();
}

void to_wire(const NodeStatus& in, msg::NodeStatus& out) {
  out.header(wire(in.header));
  out.node_id(in.node_id);
  out.role(in.role);
  out.version(in.version);
  out.vendor(in.vendor);
  out.uptime_s(in.uptime_s);
  out.health(static_cast<msg::HealthLevel>(in.health));
  std::vector<msg::Counter> counters(in.counters.size());
  for (std::size_t i = 0; i < counters.size(); ++i) {
    counters[i].name(in.counters[i].name);
    counters[i].value(in.counters[i].value);
  }
  out.counters(std::move(counters));
  out.last_error(in.last_error);
}

void from_wire(const msg::NodeStatus& in, NodeStatus& out) {
  out.header = app(in.header());
  out.node_id = in.node_id();
  out.role = in.role();
  out.version = in.version();
  out.vendor = in.vendor();
  out.uptime_s = in.uptime_s();
  out.health = static_cast<HealthLevel>(in.health());
  out.counters.clear();
  out.counters.reserve(in.counters().size());
  for (const auto& c : in.counters()) out.counters.push_back(Counter{c.name(), c.value()});
  out.last_error = in.last_error();
}

void to_wire(const MotionEvent& in, msg::MotionEvent& out) {
  out.header(wire(in.header));
  out.sensor_id(in.sensor_id);
  out.point_count(in.point_count);
  out.region_min(wire(in.region_min));
  out.region_max(wire(in.region_max));
  out.centroid(wire(in.centroid));
  std::vector<msg::Point2D> points(in.points.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = wire(in.points[i]);
  out.points(std::move(points));
}

void from_wire(const msg::MotionEvent& in, MotionEvent& out) {
  out.header = app(in.header());
  out.sensor_id = in.sensor_id();
  out.point_count = in.point_count();
  out.region_min = app(in.region_min());
  out.region_max = app(in.region_max());
  out.centroid = app(in.centroid());
  out.points.clear();
  out.points.reserve(in.points().size());
  for (const auto& p : in.points()) out.points.push_back(app(p));
}

void to_wire(const RobotGraph& in, msg::RobotGraph& out) {
  out.header(wire(in.header));
  out.robot_id(in.robot_id);
  out.revision(in.revision);
  std::vector<msg::GraphNode> nodes(in.nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes[i].pose(wire(in.nodes[i].pose));
    nodes[i].kind(in.nodes[i].kind);
    nodes[i].fixed(in.nodes[i].fixed);
  }
  out.nodes(std::move(nodes));
  std::vector<msg::GraphEdge> edges(in.edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const GraphEdge& e = in.edges[i];
    edges[i].from(e.from);
    edges[i].to(e.to);
    edges[i].measured(wire(e.measured));
    edges[i].information(e.information);
    edges[i].loss(e.loss);
    edges[i].loss_scale(e.loss_scale);
    edges[i].active(e.active);
  }
  out.edges(std::move(edges));
  out.submap_nodes(in.submap_nodes);
}

void from_wire(const msg::RobotGraph& in, RobotGraph& out) {
  out.header = app(in.header());
  out.robot_id = in.robot_id();
  out.revision = in.revision();
  out.nodes.clear();
  out.nodes.reserve(in.nodes().size());
  for (const auto& n : in.nodes())
    out.nodes.push_back(GraphNode{app(n.pose()), n.kind(), n.fixed()});
  out.edges.clear();
  out.edges.reserve(in.edges().size());
  for (const auto& e : in.edges()) {
    out.edges.push_back(GraphEdge{e.from(), e.to(), app(e.measured()), e.information(), e.loss(),
                                  e.loss_scale(), e.active()});
  }
  out.submap_nodes = in.submap_nodes();
}

}  // namespace sensornet::dds::fastdds

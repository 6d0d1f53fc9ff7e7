#include "live_node.hpp"

#include <spdlog/spdlog.h>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/app/durations.hpp"
#include "sensornet/version.hpp"

namespace sensornet::robot_node {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// Scans older than this with no odometry to place them are given up.
constexpr double kMaxScanWait = 1.0;

}  // namespace

LiveNode::LiveNode(const RobotNodeOptions& options)
    : options_(options),
      slam_(options.slam),
      participant_(
          app::participant_options(options.live.dds, "robot_node/" + options.live.robot_id)),
      odom_reader_(participant_.create_reader(topics::kRobotOdometry, {.queue_capacity = 1000})),
      scan_reader_(participant_.create_reader(topics::kRobotScan, {.queue_capacity = 200})),
      pose_writer_(participant_.create_writer(topics::kRobotPose)),
      trajectory_writer_(participant_.create_writer(topics::kRobotTrajectory)),
      map_writer_(participant_.create_writer(topics::kRobotMap)),
      status_writer_(participant_.create_writer(topics::kStatus)),
      started_(Clock::now()),
      next_map_(started_),
      next_trajectory_(started_),
      next_status_(started_),
      next_pose_(started_) {
  odom_reader_.on_sample([this](const dds::Sample<Odometry>& s) { on_odometry(s.data); });
  if (options_.slam.use_sensor_maps) {
    // Fixed sensors' maps at fusion_server's locked poses weigh the particles too.
    estimate_reader_.emplace(participant_.create_reader(topics::kSensorPose));
    sensor_map_reader_.emplace(
        participant_.create_reader(topics::kSensorMap, {.queue_capacity = 64}));
    estimate_reader_->on_sample([this](const dds::Sample<SensorPoseEstimate>& s) {
      estimates_[s.data.sensor_id] = s.data;
      evidence_dirty_ = true;
    });
    sensor_map_reader_->on_sample([this](const dds::Sample<OccupancyGrid>& s) {
      sensor_maps_[s.data.map_id] = s.data;
      evidence_dirty_ = true;
    });
  }
  scan_reader_.on_sample([this](const dds::Sample<LaserScan>& s) { on_scan(s.data); });
}

void LiveNode::on_odometry(const Odometry& odom) {
  if (odom.robot_id != options_.live.robot_id) return;
  odometry_.add(odom.header.stamp.seconds(), odom.pose.pose);
}

void LiveNode::on_scan(const LaserScan& scan) {
  // Odometry is reliable, scans best effort: a scan may arrive before the odometry
  // that brackets it. Hold it until odometry covers its last beam.
  pending_.push_back(scan);
}

void LiveNode::process_ready_scans() {
  while (!pending_.empty()) {
    const LaserScan& scan = pending_.front();
    const double t0 = scan.header.stamp.seconds();
    const double t1 = t0 + static_cast<double>(scan.ranges.size()) * double{scan.time_increment};
    const auto newest = odometry_.newest();
    if (!newest || *newest < t1) {
      if (newest && *newest - t0 > kMaxScanWait) {
        ++scans_dropped_;
        pending_.pop_front();
        continue;
      }
      return;  // wait for more odometry
    }
    const auto odom = odometry_.at(t0);
    if (!odom) {  // older than the odometry held: cannot be placed
      ++scans_dropped_;
      pending_.pop_front();
      continue;
    }
    const OdometryBuffer& buffer = odometry_;
    slam_.add_scan(scan, *odom, [&buffer, odom](double t) { return buffer.at(t).value_or(*odom); });
    pending_.pop_front();
  }
}

void LiveNode::rebuild_sensor_evidence() {
  std::vector<slam::PlacedSensorMap> placed;
  for (const auto& [id, e] : estimates_) {
    if (e.state != RegistrationState::kLocked) continue;
    const auto m = sensor_maps_.find(id);
    if (m != sensor_maps_.end()) placed.push_back({m->second, e.pose.pose});
  }
  slam_.set_sensor_evidence(
      placed.empty() ? nullptr : std::make_shared<slam::SensorEvidence>(options_.slam.map, placed));
  spdlog::info("robot {}: {} placed sensor maps used as evidence", options_.live.robot_id,
               placed.size());
}

void LiveNode::publish(bool force) {
  const auto now = Clock::now();
  const Time stamp = Time::now();
  if (slam_.stats().scans > 0 && (force || now >= next_pose_)) {
    next_pose_ = now + app::period(options_.live.pose_rate_hz);
    RobotPose p;
    p.header = {stamp, "map"};
    p.robot_id = options_.live.robot_id;
    p.pose.pose = slam_.pose();
    pose_writer_.write(p);
  }
  const bool changed = slam_.stats().steps > last_steps_published_;
  if (slam_.stats().steps > 0 && (force || (changed && now >= next_trajectory_))) {
    next_trajectory_ = now + app::period(options_.live.trajectory_rate_hz);
    Trajectory t;
    t.header = {stamp, "map"};
    t.robot_id = options_.live.robot_id;
    t.poses = slam_.trajectory();
    trajectory_writer_.write(t);
  }
  if (slam_.stats().steps > 0 && (force || (changed && now >= next_map_))) {
    next_map_ = now + app::period(options_.live.map_rate_hz);
    OccupancyGrid m = slam_.map();
    m.header = {stamp, "map"};
    m.map_id = options_.live.robot_id;
    map_writer_.write(m);
    ++maps_published_;
    last_steps_published_ = slam_.stats().steps;
  }
  if (force || now >= next_status_) {
    next_status_ = now + app::period(options_.live.status_rate_hz);
    const auto& s = slam_.stats();
    NodeStatus st;
    st.header = {stamp, ""};
    st.node_id = "robot_node/" + options_.live.robot_id;
    st.role = "robot";
    st.version = kVersion;
    st.vendor = std::string(dds::to_string(participant_.vendor()));
    st.uptime_s = std::chrono::duration<double>(now - started_).count();
    st.health = HealthLevel::kOk;
    st.counters = {{"scans", s.scans},
                   {"steps", s.steps},
                   {"resamplings", s.resamplings},
                   {"match_failures", s.match_failures},
                   {"scans_dropped", scans_dropped_},
                   {"odometry_out_of_order", odometry_.dropped()},
                   {"maps_published", maps_published_}};
    status_writer_.write(st);
  }
}

void LiveNode::run(const std::atomic<bool>& stop) {
  spdlog::info("robot {}: FastSLAM with {} particles, on {} domain {}", options_.live.robot_id,
               options_.slam.particles, dds::to_string(participant_.vendor()),
               options_.live.dds.domain);
  while (!stop.load()) {
    participant_.spin_once(50ms);
    if (evidence_dirty_ && Clock::now() >= next_evidence_) {
      // Rebuilding costs a pass over every sensor map: at most every 5 s.
      evidence_dirty_ = false;
      next_evidence_ = Clock::now() + 5s;
      rebuild_sensor_evidence();
    }
    process_ready_scans();
    publish(false);
  }
  publish(true);
  // Latched topics: late readers get them from this writer only while it lives.
  map_writer_.wait_for_acks(2s);
  trajectory_writer_.wait_for_acks(2s);
  spdlog::info("robot {}: stopped after {} scans, {} filter steps", options_.live.robot_id,
               slam_.stats().scans, slam_.stats().steps);
}

}  // namespace sensornet::robot_node

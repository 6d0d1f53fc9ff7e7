#include "sensornet/robot_node/robot_core.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "sensornet/pose_graph/graph_message.hpp"
#include "sensornet/version.hpp"

namespace sensornet::robot_node {
namespace {

// Scans older than this with no odometry to place them are given up.
constexpr double kMaxScanWait = 1.0;
// Odometry held to place scans: a node behind a fast replay (or a slow machine) places its
// backlog of scans for up to this long instead of dropping them (60 Hz: ~2 MB).
constexpr double kOdometryKept = 600.0;
// Rebuilding the sensor evidence costs a pass over every sensor map.
constexpr double kEvidencePeriod = 5.0;

}  // namespace

RobotCore::RobotCore(const RobotNodeOptions& options, std::string vendor, double now)
    : options_(options),
      vendor_(std::move(vendor)),
      slam_(options.slam, options.backend),
      odometry_(kOdometryKept),
      odometry_gate_(options.input),
      started_(now),
      next_evidence_(now),
      next_status_(now),
      next_pose_(now) {}

void RobotCore::on_odometry(const Odometry& odom) {
  if (odom.robot_id != options_.live.robot_id) return;
  if (auto r = validation::check_odometry(odom, options_.input)) {
    rejections_.record("odometry", odom.robot_id, *r);
    return;
  }
  const double t = odom.header.stamp.seconds();
  const validation::OdometryGate::Verdict v = odometry_gate_.admit(t, odom.pose.pose);
  if (v.rejection) {
    rejections_.record("odometry", odom.robot_id, *v.rejection);
    return;
  }
  if (v.reset) {
    spdlog::warn(
        "robot {}: odometry jumped to ({:.3f}, {:.3f}, {:.3f}) and stayed there {} s: taken "
        "as a reset, re-anchored on the last good pose",
        odom.robot_id, odom.pose.pose.x, odom.pose.pose.y, odom.pose.pose.theta,
        options_.input.odometry_reset_after);
  }
  odometry_.add(t, v.pose);
}

void RobotCore::on_scan(const LaserScan& scan) {
  if (auto r = validation::check_scan(scan, options_.input)) {
    rejections_.record("scan", scan.sensor_id, *r);
    return;
  }
  pending_.push_back(scan);
}

void RobotCore::on_sensor_estimate(const SensorPoseEstimate& estimate) {
  if (!options_.slam.use_sensor_maps) return;
  if (auto r = validation::check_estimate(estimate, options_.input)) {
    rejections_.record("sensor estimate", estimate.sensor_id, *r);
    return;
  }
  estimates_[estimate.sensor_id] = estimate;
  evidence_dirty_ = true;
}

void RobotCore::on_sensor_map(const OccupancyGrid& map) {
  if (!options_.slam.use_sensor_maps) return;
  if (auto r = validation::check_map(map, options_.input)) {
    rejections_.record("sensor map", map.map_id, *r);
    return;
  }
  sensor_maps_[map.map_id] = map;
  evidence_dirty_ = true;
}

void RobotCore::process_ready_scans(std::size_t max_scans) {
  for (std::size_t done = 0; !pending_.empty() && done < max_scans; ++done) {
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
    last_scan_stamp_ = scan.header.stamp;
    pending_.pop_front();
    last_scan_time_ = t0;
    // The map (or path) after this scan is due: published before the next scan changes it.
    if (map_due(t0) || trajectory_due(t0)) return;
  }
}

bool RobotCore::due_on_scans(double data_time, double next, double rate_hz,
                             uint64_t revision_sent) const {
  // A stamp far behind the next due time: the scans' clock was reset (a new log, a robot
  // whose clock jumped), and the period starts again.
  return slam_.revision() > revision_sent &&
         (data_time >= next || data_time < next - 2.0 * (1.0 / rate_hz));
}

bool RobotCore::map_due(double data_time) const {
  return due_on_scans(data_time, next_map_, options_.live.map_rate_hz, last_revision_published_);
}

bool RobotCore::trajectory_due(double data_time) const {
  return due_on_scans(data_time, next_trajectory_, options_.live.trajectory_rate_hz,
                      last_revision_trajectory_);
}

void RobotCore::rebuild_sensor_evidence() {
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

RobotOutputs RobotCore::tick(double now, const Time& stamp, std::size_t max_scans) {
  if (evidence_dirty_ && now >= next_evidence_) {
    evidence_dirty_ = false;
    next_evidence_ = now + kEvidencePeriod;
    rebuild_sensor_evidence();
  }
  process_ready_scans(max_scans);
  return due(now, stamp, false);
}

RobotOutputs RobotCore::finish(double now, const Time& stamp) {
  // Scans odometry covers that a due map held back (the map is the final one anyway).
  while (true) {
    const std::size_t before = pending_.size();
    process_ready_scans(std::numeric_limits<std::size_t>::max());
    if (pending_.empty() || pending_.size() == before) break;
  }
  slam_.finish();  // the back end's final optimisation
  return due(now, stamp, true);
}

void RobotCore::add_graph_outputs(RobotOutputs& out, const Time& stamp, bool force) {
  const backend::SubmapBackend* back = slam_.back_end();
  if (back == nullptr) return;
  const std::string& robot = options_.live.robot_id;
  const std::size_t finished = back->finished_submap_count();
  // A finished submap never changes in its own frame: each is sent once, and being latched
  // per instance a late joiner still gets them all.
  for (; submaps_published_ < finished; ++submaps_published_) {
    OccupancyGrid& g = out.submaps.emplace_back(back->submap_grid(submaps_published_));
    g.map_id = robot + "/submap/" + std::to_string(back->submap_node(submaps_published_));
    g.header = {stamp, g.map_id};
  }
  const std::size_t optimizations = back->stats().optimizations;
  const bool changed = optimizations != graph_optimizations_ || finished != graph_submaps_;
  const double period = options_.publish.graph_period;
  // As due_on_scans(): a stamp far behind the due time is a reset clock.
  const bool period_over =
      last_scan_time_ >= next_graph_ || last_scan_time_ < next_graph_ - 2.0 * std::max(period, 1.0);
  if (!(force || (changed && period_over)) || back->scans() == 0) return;
  next_graph_ = last_scan_time_ + period;
  graph_optimizations_ = optimizations;
  graph_submaps_ = finished;
  std::vector<uint32_t> submap_nodes;
  submap_nodes.reserve(finished);
  for (std::size_t i = 0; i < finished; ++i) submap_nodes.push_back(back->submap_node(i));
  RobotGraph& g = out.graph.emplace(pose_graph::to_message(back->graph(), std::move(submap_nodes)));
  g.header = {last_scan_stamp_, "map"};
  g.robot_id = robot;
  g.revision = optimizations;
}

RobotOutputs RobotCore::due(double now, const Time& stamp, bool force) {
  const LiveOptions& live = options_.live;
  const slam::FastSlamStats s = slam_.stats();
  RobotOutputs out;
  if (s.scans > 0 && (force || now >= next_pose_)) {
    next_pose_ = now + 1.0 / live.pose_rate_hz;
    RobotPose& p = out.pose.emplace();
    // The pose at the last scan, stamped with that scan's time (the robot's clock, as its
    // odometry): a transform lookup pairs it with that scan and the odometry of its time.
    p.header = {last_scan_stamp_, "map"};
    p.robot_id = live.robot_id;
    p.pose.pose = slam_.pose();
  }
  // The path and the map only when a filter step or an optimisation changed them.
  // revision() > 0: a first filter step or a first submap, something to publish.
  if (slam_.revision() > 0 && (force || trajectory_due(last_scan_time_))) {
    next_trajectory_ = last_scan_time_ + 1.0 / live.trajectory_rate_hz;
    last_revision_trajectory_ = slam_.revision();
    Trajectory& t = out.trajectory.emplace();
    t.header = {stamp, "map"};
    t.robot_id = live.robot_id;
    t.poses = slam_.trajectory();
  }
  if (slam_.revision() > 0 && (force || map_due(last_scan_time_))) {
    next_map_ = last_scan_time_ + 1.0 / live.map_rate_hz;
    OccupancyGrid& m = out.map.emplace(force ? slam_.map() : slam_.live_map());
    m.header = {stamp, "map"};
    m.map_id = live.robot_id;
    ++maps_published_;
    last_map_stamp_ns_ = stamp.nanoseconds();
    last_revision_published_ = slam_.revision();
  }
  add_graph_outputs(out, stamp, force);
  if (force || now >= next_status_) {
    next_status_ = now + 1.0 / live.status_rate_hz;
    NodeStatus& st = out.status.emplace();
    st.header = {stamp, ""};
    st.node_id = "robot_node/" + live.robot_id;
    st.role = "robot";
    st.version = kVersion;
    st.vendor = vendor_;
    st.uptime_s = now - started_;
    st.health = rejections_.total() > 0 ? HealthLevel::kWarn : HealthLevel::kOk;
    st.last_error = rejections_.last();
    st.counters = {{"scans", s.scans},
                   {"steps", s.steps},
                   {"resamplings", s.resamplings},
                   {"match_failures", s.match_failures},
                   {"scans_dropped", scans_dropped_},
                   {"scans_pending", pending_.size()},
                   {"odometry_out_of_order", odometry_.dropped()},
                   {"maps_published", maps_published_},
                   // A reader that keeps only the newest map can tell it has the last one.
                   {"map_stamp_ms", static_cast<uint64_t>(last_map_stamp_ns_ / 1'000'000)},
                   {"odometry_resets", odometry_gate_.resets()}};
    rejections_.append_counters(st.counters);
    if (const auto* back = slam_.back_end()) {
      const backend::BackendStats b = back->stats();
      st.counters.push_back({"submaps", b.submaps});
      st.counters.push_back({"loop_closures", b.closures_accepted});
      st.counters.push_back({"loop_closures_rejected",
                             b.closures_ambiguous + b.closures_unrefined + b.closures_outliers});
      st.counters.push_back({"optimizations", b.optimizations});
    }
  }
  return out;
}

}  // namespace sensornet::robot_node

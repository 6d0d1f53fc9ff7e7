#include "live_node.hpp"

#include <spdlog/spdlog.h>

#include <string>

#include "sensornet/app/dds_cli.hpp"

namespace sensornet::robot_node {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
constexpr std::size_t kScansPerPass = 4;

}  // namespace

LiveNode::LiveNode(const RobotNodeOptions& options)
    : options_(options),
      participant_(
          app::participant_options(options.live.dds, "robot_node/" + options.live.robot_id)),
      started_(Clock::now()),
      core_(options, std::string(dds::to_string(participant_.vendor())), 0.0),
      // The hand-off queues cover the node's longest pass away from them: the back end's
      // full re-rendering of the map after a solve. A 10x replay of the demo (a 40 Hz lidar,
      // 50 Hz odometry: 400 scans and 500 odometry samples a second) overflowed a 200-scan
      // queue by 212 scans, a pass of over half a second. 4 000 scans of a UTM-30LX are
      // 17 MB, held only while the node is behind.
      odom_reader_(participant_.create_reader(topics::kRobotOdometry, {.queue_capacity = 10000})),
      scan_reader_(participant_.create_reader(topics::kRobotScan, {.queue_capacity = 4000})),
      pose_writer_(participant_.create_writer(topics::kRobotPose)),
      trajectory_writer_(participant_.create_writer(topics::kRobotTrajectory)),
      map_writer_(participant_.create_writer(topics::kRobotMap)),
      status_writer_(participant_.create_writer(topics::kStatus)) {
  odom_reader_.on_sample([this](const dds::Sample<Odometry>& s) { core_.on_odometry(s.data); });
  if (options_.slam.use_sensor_maps) {
    // Fixed sensors' maps at fusion_server's locked poses weigh the particles too.
    estimate_reader_.emplace(participant_.create_reader(topics::kSensorPose));
    sensor_map_reader_.emplace(
        participant_.create_reader(topics::kSensorMap, {.queue_capacity = 64}));
    estimate_reader_->on_sample(
        [this](const dds::Sample<SensorPoseEstimate>& s) { core_.on_sensor_estimate(s.data); });
    sensor_map_reader_->on_sample(
        [this](const dds::Sample<OccupancyGrid>& s) { core_.on_sensor_map(s.data); });
  }
  scan_reader_.on_sample([this](const dds::Sample<LaserScan>& s) { core_.on_scan(s.data); });
  if (options_.backend.enabled) {
    graph_writer_.emplace(participant_.create_writer(topics::kRobotGraph));
    submap_writer_.emplace(participant_.create_writer(topics::kRobotSubmap));
  }
}

double LiveNode::now() const {
  return std::chrono::duration<double>(Clock::now() - started_).count();
}

void LiveNode::publish(const RobotOutputs& out) {
  if (out.pose) pose_writer_.write(*out.pose);
  if (out.trajectory) trajectory_writer_.write(*out.trajectory);
  if (out.map) map_writer_.write(*out.map);
  // The submaps before the graph that lists them (a reader may still see either first: two
  // writers, no order between them).
  if (submap_writer_)
    for (const OccupancyGrid& g : out.submaps) submap_writer_->write(g);
  if (out.graph && graph_writer_) graph_writer_->write(*out.graph);
  if (out.status) status_writer_.write(*out.status);
}

void LiveNode::run(const std::atomic<bool>& stop) {
  if (options_.backend.enabled) {
    spdlog::info("robot {}: the back end (submaps, pose graph, loop closure), on {} domain {}",
                 options_.live.robot_id, dds::to_string(participant_.vendor()),
                 options_.live.dds.domain);
  } else {
    spdlog::info("robot {}: FastSLAM with {} particles, on {} domain {}", options_.live.robot_id,
                 options_.slam.particles, dds::to_string(participant_.vendor()),
                 options_.live.dds.domain);
  }
  while (!stop.load()) {
    // With a backlog, only a glance at the queues between passes.
    participant_.spin_once(core_.pending_scans() > 0 ? 1ms : 50ms);
    // A few scans per pass, then back to the DDS queues (FastSLAM costs ms per scan).
    publish(core_.tick(now(), Time::now(), kScansPerPass));
  }
  // What the readers have already received goes into the final map and path too: a writer
  // that saw its samples acknowledged must find them there.
  participant_.spin_once(0ms);
  publish(core_.finish(now(), Time::now()));
  // Latched topics: late readers get them from this writer only while it lives.
  map_writer_.wait_for_acks(2s);
  trajectory_writer_.wait_for_acks(2s);
  if (graph_writer_) graph_writer_->wait_for_acks(2s);
  if (submap_writer_) submap_writer_->wait_for_acks(2s);
  spdlog::info("robot {}: stopped after {} scans, {} filter steps", options_.live.robot_id,
               core_.pipeline().stats().scans, core_.pipeline().stats().steps);
}

}  // namespace sensornet::robot_node

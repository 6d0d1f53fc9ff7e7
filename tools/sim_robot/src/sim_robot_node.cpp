#include "sensornet/sim_robot/sim_robot_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <thread>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/app/durations.hpp"
#include "sensornet/version.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::sim_robot {
namespace {

using robot_sim::CarmenTrajectoryStats;
using robot_sim::SimRobotOptions;
using robot_sim::SimulatedRobot;
using robot_sim::StepKind;

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::shared_ptr<const sim::World> build_world(const SimRobotNodeOptions& o) {
  spdlog::info("building the world from {} at {} m", o.world_carmen.string(), o.world_resolution);
  worlds::CarmenWorldOptions wo;
  wo.resolution = o.world_resolution;
  return worlds::world_from_carmen(o.world_carmen, wo);
}

// Sleeps until `due` in short steps, so that a stop request is seen at once.
void sleep_until(Clock::time_point due, const std::atomic<bool>& stop) {
  while (!stop.load()) {
    const auto now = Clock::now();
    if (now >= due) return;
    std::this_thread::sleep_for(std::min<Clock::duration>(due - now, 100ms));
  }
}

}  // namespace

robot_sim::SimRobotOptions robot_options(const SimRobotNodeOptions& o,
                                         std::shared_ptr<const sim::World> world, Time now) {
  SimRobotOptions r;
  r.world = std::move(world);
  if (!o.trajectory_log.empty()) {
    CarmenTrajectoryStats stats;
    r.trajectory = load_carmen_trajectory(o.trajectory_log, o.trajectory, &stats);
    if (stats.skipped > 0) {
      spdlog::warn("{}: {} of {} poses skipped: timestamp not after the previous pose's",
                   o.trajectory_log.string(), stats.skipped, stats.flaser);
    }
    if (stats.restamped) {
      spdlog::warn("{}: timestamps not increasing, poses stamped every {} s by their order",
                   o.trajectory_log.string(), o.trajectory.index_period);
    }
    if (o.wall_stamps) {
      const int64_t shift = now.nanoseconds() - r.trajectory.front().stamp.nanoseconds();
      for (auto& p : r.trajectory) p.stamp = Time::from_nanoseconds(p.stamp.nanoseconds() + shift);
    }
  } else {
    r.waypoints = o.waypoints;
    if (o.wall_stamps) r.start_time = now;
  }
  r.speed = o.speed;
  r.max_angular_rate = o.max_angular_rate;
  r.initial_heading = o.initial_heading;
  r.scan_timing = o.scan_timing;
  r.lidar =
      o.lidar_model == "urg04lx" ? sim::DeviceModel::urg_04lx_ug01() : sim::DeviceModel::utm_30lx();
  r.mounting = o.mounting;
  r.scan_every = o.scan_every;
  r.distortion = o.distortion;
  r.lidar_noise = o.lidar_noise;
  r.sensor_id = o.sensor_id.empty() ? o.robot_id : o.sensor_id;
  r.laser_frame_id = r.sensor_id + "_laser";
  r.odom_rate_hz = o.odom_rate_hz;
  r.noise = o.noise;
  r.robot_id = o.robot_id;
  r.seed = o.seed;
  return r;
}

SimRobotNode::SimRobotNode(const SimRobotNodeOptions& options)
    : options_(options),
      world_(build_world(options)),
      participant_(app::participant_options(options.dds, "sim_robot/" + options.robot_id)),
      odom_writer_(participant_.create_writer(topics::kRobotOdometry)),
      scan_writer_(participant_.create_writer(topics::kRobotScan)),
      status_writer_(participant_.create_writer(topics::kStatus)),
      started_(Clock::now()) {}

void SimRobotNode::publish_status(HealthLevel health, const std::string& last_error) {
  NodeStatus s;
  s.header.stamp = Time::now();
  s.node_id = options_.robot_id;
  s.role = "robot-sim";
  s.version = kVersion;
  s.vendor = std::string(dds::to_string(participant_.vendor()));
  s.uptime_s = std::chrono::duration<double>(Clock::now() - started_).count();
  s.health = health;
  if (robot_) {
    s.counters = {{"odometry", robot_->odometry_count()},
                  {"scans", robot_->scan_count()},
                  {"progress_permille", static_cast<uint64_t>(robot_->progress() * 1000.0)}};
  }
  s.last_error = last_error;
  status_writer_.write(s);
}

bool SimRobotNode::run(const std::atomic<bool>& stop) {
  const auto status_period = app::period(options_.status_rate_hz);
  auto next_status = Clock::now();
  spdlog::info("{}: running on {} domain {}", options_.robot_id,
               dds::to_string(participant_.vendor()), options_.dds.domain);

  bool reader_ready = false;
  if (options_.wait_for_reader > 0.0) {
    spdlog::info("{}: waiting up to {} s for a reader of {}", options_.robot_id,
                 options_.wait_for_reader, topics::kRobotScan.name);
    const auto deadline = Clock::now() + app::seconds(options_.wait_for_reader);
    bool matched = false;
    while (!stop.load() && Clock::now() < deadline) {
      if (Clock::now() >= next_status) {
        next_status = Clock::now() + status_period;
        publish_status(HealthLevel::kWarn, "waiting for a scan reader");
      }
      if (scan_writer_.wait_for_matched(options_.wait_for_readers, 100ms)) {
        matched = true;
        break;
      }
    }
    if (stop.load()) return false;
    if (matched) {
      // The SLAM consumer reads odometry too; the first odometry sample is then
      // held until it is acknowledged (below).
      reader_ready = odom_writer_.wait_for_matched(
          options_.wait_for_readers, std::max(Clock::duration::zero(), deadline - Clock::now()));
      // Matched here is not yet discovered there: a reader may learn of these writers after
      // the first samples. Their transient-local history (kReliableHistory) delivers those
      // samples to it all the same, so there is nothing to wait for.
    } else {
      spdlog::warn("{}: no scan reader after {} s, starting anyway", options_.robot_id,
                   options_.wait_for_reader);
    }
  }

  robot_ = std::make_unique<SimulatedRobot>(robot_options(options_, world_, Time::now()));
  const double duration =
      static_cast<double>(robot_->end_time().nanoseconds() - robot_->start_time().nanoseconds()) *
      1e-9;
  spdlog::info("{}: driving a {:.1f} s path ({}), {}", options_.robot_id, duration,
               options_.trajectory_log.empty() ? "waypoints" : options_.trajectory_log.string(),
               options_.realtime ? fmt::format("realtime x{}", options_.realtime_factor)
                                 : std::string("as fast as possible"));
  const int64_t start_ns = robot_->start_time().nanoseconds();
  auto wall_start = Clock::now();
  bool first_odometry = true;
  const auto progress_period = app::seconds(options_.progress_interval);
  auto next_progress = wall_start + progress_period;
  bool completed = false;
  while (!stop.load()) {
    auto step = robot_->next();
    if (!step) {
      completed = true;
      break;
    }
    if (options_.realtime) {
      const double sim_s = static_cast<double>(step->stamp.nanoseconds() - start_ns) * 1e-9;
      sleep_until(wall_start + app::seconds(sim_s / options_.realtime_factor), stop);
      if (stop.load()) break;
    }
    if (step->kind == StepKind::kOdometry) {
      odom_writer_.write(step->odom);
      if (first_odometry && reader_ready) {
        // Volatile samples sent before the reader has discovered this writer are
        // dropped (docs/architecture.md). Its acknowledgement of the first
        // odometry sample says it has: drive from then on (the path's clock restarts).
        if (!odom_writer_.wait_for_acks(app::seconds(options_.wait_for_reader))) {
          spdlog::warn("{}: first odometry not acknowledged; driving anyway", options_.robot_id);
        }
        wall_start = Clock::now();
      }
      first_odometry = false;
    } else {
      scan_writer_.write(step->scan);
    }
    const auto now = Clock::now();
    if (now >= next_status) {
      next_status = now + status_period;
      publish_status(HealthLevel::kOk, "");
    }
    if (options_.progress_interval > 0.0 && now >= next_progress) {
      next_progress = now + progress_period;
      spdlog::info("{}: {:5.1f} % ({:.1f} of {:.1f} s), {} odometry, {} scans", options_.robot_id,
                   robot_->progress() * 100.0,
                   static_cast<double>(step->stamp.nanoseconds() - start_ns) * 1e-9, duration,
                   robot_->odometry_count(), robot_->scan_count());
    }
  }
  publish_status(HealthLevel::kOk, completed ? "" : "stopped before the end of the path");
  // Reliable topics: let the readers have the last samples before the process goes.
  if (!odom_writer_.wait_for_acks(2s)) {
    spdlog::warn("{}: last odometry not acknowledged by every reader", options_.robot_id);
  }
  if (!status_writer_.wait_for_acks(1s)) {
    spdlog::warn("{}: last status not acknowledged by every reader", options_.robot_id);
  }
  const Pose2D end =
      robot_->true_trajectory().empty() ? Pose2D{} : robot_->true_trajectory().back().pose;
  const Pose2D& odom = robot_->odometry_pose();
  spdlog::info("{}: {} after {} odometry, {} scans; odometry error at the end {:.3f} m",
               options_.robot_id, completed ? "path done" : "stopped", robot_->odometry_count(),
               robot_->scan_count(), std::hypot(odom.x - end.x, odom.y - end.y));
  return completed;
}

}  // namespace sensornet::sim_robot

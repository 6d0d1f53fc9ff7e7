#include "source_factory.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "sensornet/lidar/hokuyo_scip.hpp"
#include "sensornet/logs/log_lidar_source.hpp"
#include "sensornet/mapping/map_io.hpp"
#include "sensornet/sim/simulated_lidar_source.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::sensor_node {
namespace {

// Replays a log paced by its timestamps (rate 1 = as recorded, 0 = no pacing).
class PacedLogSource final : public lidar::LidarSource {
 public:
  PacedLogSource(std::unique_ptr<logs::LogLidarSource> log, double rate)
      : log_(std::move(log)), rate_(rate) {}
  std::optional<LaserScan> next(std::chrono::milliseconds timeout) override {
    auto scan = log_->next(timeout);
    if (!scan || rate_ <= 0.0) return scan;
    const double t = scan->header.stamp.seconds();
    const auto now = std::chrono::steady_clock::now();
    if (!start_) {
      start_ = now;
      first_stamp_ = t;
    }
    const auto due = *start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>((t - first_stamp_) / rate_));
    if (due > now) std::this_thread::sleep_until(due);
    return scan;
  }
  bool finished() const override { return log_->finished(); }
  lidar::LidarInfo info() const override { return log_->info(); }
  lidar::LidarStats stats() const override { return log_->stats(); }

 private:
  std::unique_ptr<logs::LogLidarSource> log_;
  double rate_;
  std::optional<std::chrono::steady_clock::time_point> start_;
  double first_stamp_ = 0.0;
};

std::shared_ptr<sim::World> load_world(const SimSourceOptions& sim) {
  if (!sim.world_carmen.empty()) {
    spdlog::info("building the world from {} at {} m", sim.world_carmen.string(),
                 sim.world_resolution);
    worlds::CarmenWorldOptions wo;
    wo.resolution = sim.world_resolution;
    return worlds::world_from_carmen(sim.world_carmen, wo);
  }
  return std::make_shared<sim::World>(mapping::load_map(sim.world_yaml));
}

}  // namespace

std::unique_ptr<lidar::LidarSource> make_source(const SensorNodeOptions& options) {
  switch (options.source.kind) {
    case SourceOptions::Kind::kHokuyo: {
      lidar::HokuyoOptions h;
      h.device = options.source.hokuyo.device;
      h.baud = options.source.hokuyo.baud;
      h.mode = options.source.hokuyo.continuous ? lidar::AcquisitionMode::kContinuous
                                                : lidar::AcquisitionMode::kSingle;
      h.sensor_id = options.node_id;
      h.frame_id = options.node_id + "_laser";
      return std::make_unique<lidar::HokuyoScip>(h);
    }
    case SourceOptions::Kind::kCarmen: {
      logs::ReaderOptions r;
      r.sensor_id = options.node_id;
      r.frame_id = options.node_id + "_laser";
      return std::make_unique<PacedLogSource>(
          std::make_unique<logs::LogLidarSource>(options.source.carmen.file, r),
          options.source.carmen.rate);
    }
    case SourceOptions::Kind::kSim: {
      const auto& s = options.source.sim;
      auto world = load_world(s);
      if (!world->inside(s.pose.x, s.pose.y)) {
        throw std::runtime_error("source.sim.pose (" + std::to_string(s.pose.x) + ", " +
                                 std::to_string(s.pose.y) + ") is outside the world");
      }
      if (world->occupied(s.pose.x, s.pose.y)) {
        throw std::runtime_error("source.sim.pose (" + std::to_string(s.pose.x) + ", " +
                                 std::to_string(s.pose.y) + ") is inside a wall");
      }
      const Time start = Time::now();
      for (const auto& w : s.walkers) {
        sim::Walker walker;
        walker.path = w.path;
        walker.speed = w.speed;
        walker.radius = w.radius;
        walker.start_time = start.seconds();  // walkers set off when the sensor starts
        world->add_walker(walker);
      }
      sim::SimulatedLidarSourceOptions so;
      // The lidar stands at the mounting offset from the sensor unit's true pose.
      const Pose2D& m = options.mounting;
      so.sensor_pose = {s.pose.x + std::cos(s.pose.theta) * m.x - std::sin(s.pose.theta) * m.y,
                        s.pose.y + std::sin(s.pose.theta) * m.x + std::cos(s.pose.theta) * m.y,
                        s.pose.theta + m.theta};
      so.start_time = start;
      so.realtime = s.realtime;
      so.seed = s.seed;
      if (s.max_scans > 0) so.max_scans = s.max_scans;
      so.scan_interval = s.scan_interval;
      so.lidar.sensor_id = options.node_id;
      so.lidar.frame_id = options.node_id + "_laser";
      const sim::DeviceModel model =
          s.model == "utm30lx" ? sim::DeviceModel::utm_30lx() : sim::DeviceModel::urg_04lx_ug01();
      return std::make_unique<sim::SimulatedLidarSource>(world, model, so);
    }
  }
  throw std::runtime_error("unknown source type");
}

}  // namespace sensornet::sensor_node

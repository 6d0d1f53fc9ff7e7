#include "fusion_node.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>
#include <string>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/validation/log_safe.hpp"
#include "sensornet/validation/message_checks.hpp"

namespace sensornet::fusion_server {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

}  // namespace

FusionNode::FusionNode(const FusionServerOptions& options)
    : options_(options),
      participant_(app::participant_options(options.server.dds, "fusion_server")),
      started_(Clock::now()),
      driver_(options,
              {.vendor = std::string(dds::to_string(participant_.vendor())),
               .join_in_background = true},
              0.0),
      sensor_map_reader_(
          participant_.create_reader(topics::kSensorMap, {.on_vendor_thread = true})),
      scan_reader_(participant_.create_reader(topics::kSensorScan, {.queue_capacity = 400})),
      motion_reader_(participant_.create_reader(topics::kSensorMotion, {.queue_capacity = 64})),
      status_reader_(participant_.create_reader(topics::kStatus, {.queue_capacity = 64})),
      discovery_reader_(participant_.create_reader(topics::kStatus, {.on_vendor_thread = true})),
      robot_map_reader_(participant_.create_reader(topics::kRobotMap, {.queue_capacity = 4})),
      estimate_writer_(participant_.create_writer(topics::kSensorPose)),
      global_map_writer_(participant_.create_writer(topics::kGlobalMap)),
      status_writer_(participant_.create_writer(topics::kStatus)) {
  sensor_map_reader_.on_sample([this](const dds::Sample<OccupancyGrid>& s) {
    keep_local_map(dds::Sample<OccupancyGrid>(s));
  });
  scan_reader_.on_sample([this](const dds::Sample<LaserScan>& s) {
    driver_.on_scan(s.data, now(), s.info.publisher);
  });
  motion_reader_.on_sample([this](const dds::Sample<MotionEvent>& s) {
    driver_.on_motion(s.data, now(), s.info.publisher);
  });
  status_reader_.on_sample([this](const dds::Sample<NodeStatus>& s) {
    driver_.on_status(s.data, now(), s.info.publisher);
  });
  discovery_reader_.on_sample(
      [this](const dds::Sample<NodeStatus>& s) { note_discovered(s.data, s.info.publisher); });
  robot_map_reader_.on_sample([this](const dds::Sample<OccupancyGrid>& s) {
    driver_.on_robot_map(s.data, now(), s.info.publisher);
  });
  if (options_.joining.enabled) {
    robot_graph_reader_.emplace(
        participant_.create_reader(topics::kRobotGraph, {.queue_capacity = 4}));
    robot_graph_reader_->on_sample([this](const dds::Sample<RobotGraph>& s) {
      driver_.on_robot_graph(s.data, now(), s.info.publisher);
    });
    robot_submap_reader_.emplace(
        participant_.create_reader(topics::kRobotSubmap, {.queue_capacity = 4096}));
    robot_submap_reader_->on_sample([this](const dds::Sample<OccupancyGrid>& s) {
      driver_.on_robot_submap(s.data, now(), s.info.publisher);
    });
  }
}

void FusionNode::note_discovered(const NodeStatus& status, uint64_t publisher) {
  if (validation::check_status(status)) return;  // the status reader on the step thread says why
  std::lock_guard lock(discovered_mutex_);
  if (!discovered_.first(status.node_id)) return;
  spdlog::info("{}: discovered (first status over DDS; participant {:016x}; {} nodes)",
               validation::printable(status.node_id), publisher, discovered_.size());
}

void FusionNode::keep_local_map(dds::Sample<OccupancyGrid>&& sample) {
  const std::string id = sample.data.map_id;
  if (pending_maps_.offer(id, std::move(sample)) || maps_overflow_logged_.exchange(true)) return;
  spdlog::warn(
      "local maps of more than {} sensor ids arrived between two steps; the rest wait for "
      "their next map",
      kMaxPendingMaps);
}

void FusionNode::take_local_maps() {
  for (const auto& [id, s] : pending_maps_.take())
    driver_.on_local_map(s.data, now(), s.info.publisher);
}

double FusionNode::now() const {
  return std::chrono::duration<double>(Clock::now() - started_).count();
}

void FusionNode::publish(const FusionOutputs& out) {
  for (const SensorPoseEstimate& e : out.estimates) estimate_writer_.write(e);
  if (out.global_map) global_map_writer_.write(*out.global_map);
  if (out.status) status_writer_.write(*out.status);
}

void FusionNode::run(const std::atomic<bool>& stop) {
  spdlog::info("fusion_server: registering against robot '{}' on {} domain {}",
               options_.server.robot_id, dds::to_string(participant_.vendor()),
               options_.server.dds.domain);
  while (!stop.load()) {
    participant_.spin_once(50ms);
    take_local_maps();
    publish(driver_.tick(now(), Time::now()));
  }
  take_local_maps();
  publish(driver_.finish(now(), Time::now()));
  // Latched topics: late readers get them from this writer only while it lives.
  estimate_writer_.wait_for_acks(2s);
  global_map_writer_.wait_for_acks(2s);
  std::size_t locked = 0;
  const auto& sensors = driver_.core().sensors();
  for (const auto& [id, r] : sensors) locked += r.state == RegistrationState::kLocked;
  std::string by;
  const auto& by_trigger = driver_.core().registrations_by_trigger();
  for (std::size_t k = 1; k < by_trigger.size(); ++k) {
    if (by_trigger[k] == 0) continue;
    by += (by.empty() ? "" : ", ") + std::to_string(by_trigger[k]) + " " +
          std::string(fusion::to_string(static_cast<fusion::Trigger>(k)));
  }
  spdlog::info("fusion_server: stopped; {} of {} sensors locked, {} registrations ({})", locked,
               sensors.size(), driver_.core().registrations(), by);
  // The periodic saves log their failures and go on; the last one is what a restart resumes
  // from, so its failure is the exit code's (1) too.
  if (!driver_.save_error().empty()) {
    throw std::runtime_error("the final save failed: " + driver_.save_error());
  }
}

}  // namespace sensornet::fusion_server

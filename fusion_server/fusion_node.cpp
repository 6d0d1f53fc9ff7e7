#include "fusion_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/app/durations.hpp"
#include "sensornet/fusion/fusion_state_store.hpp"
#include "sensornet/fusion/map_outputs.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/version.hpp"

namespace sensornet::fusion_server {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
constexpr double kDeg = 180.0 / M_PI;

bool finite(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

// The shell's checks of what peers send (the core assumes well-formed messages): a
// malformed sample throws, is counted in rejected_inputs and costs that sample only.
void check_local_map(const OccupancyGrid& m) {
  if (m.map_id.empty()) throw std::invalid_argument("no map id");
  if (!(std::isfinite(m.resolution) && m.resolution > 0.0) || !finite(m.origin))
    throw std::invalid_argument("resolution or origin not finite and positive");
  if (m.width == 0 || m.height == 0 || m.data.size() != std::size_t{m.width} * m.height)
    throw std::invalid_argument("empty or inconsistent grid (" + std::to_string(m.data.size()) +
                                " cells for " + std::to_string(m.width) + " x " +
                                std::to_string(m.height) + ")");
}

// Sources write +-inf for no return / too close; NaN is never a reading.
void check_scan(const LaserScan& s) {
  if (s.sensor_id.empty()) throw std::invalid_argument("no sensor id");
  if (s.ranges.empty()) throw std::invalid_argument("no ranges");
  if (!std::isfinite(s.angle_min) || !std::isfinite(s.angle_increment) ||
      !(s.angle_increment != 0.0F))
    throw std::invalid_argument("angle_min or angle_increment not finite and non-zero");
  if (!s.intensities.empty() && s.intensities.size() != s.ranges.size())
    throw std::invalid_argument("intensities and ranges differ in size");
  std::size_t nan = 0;
  for (const float r : s.ranges) nan += std::isnan(r) ? 1U : 0U;
  if (nan > 0) throw std::invalid_argument(std::to_string(nan) + " NaN ranges");
}

}  // namespace

FusionNode::FusionNode(const FusionServerOptions& options)
    : options_(options),
      core_(options.fusion),
      participant_(app::participant_options(options.server.dds, "fusion_server")),
      sensor_map_reader_(participant_.create_reader(topics::kSensorMap, {.queue_capacity = 64})),
      scan_reader_(participant_.create_reader(topics::kSensorScan, {.queue_capacity = 400})),
      motion_reader_(participant_.create_reader(topics::kSensorMotion, {.queue_capacity = 64})),
      status_reader_(participant_.create_reader(topics::kStatus, {.queue_capacity = 64})),
      robot_map_reader_(participant_.create_reader(topics::kRobotMap, {.queue_capacity = 4})),
      estimate_writer_(participant_.create_writer(topics::kSensorPose)),
      global_map_writer_(participant_.create_writer(topics::kGlobalMap)),
      status_writer_(participant_.create_writer(topics::kStatus)),
      started_(Clock::now()),
      next_step_(started_),
      next_map_(started_),
      next_status_(started_),
      next_save_(started_) {
  for (const auto& [id, guess] : options_.server.guesses) core_.set_guess(id, guess);
  if (!options_.server.state_dir.empty()) {
    // A damaged state is reported and set aside, never silently half-used.
    try {
      const auto restored = fusion::load_state(options_.server.state_dir);
      core_.restore(restored, 0.0);
      if (!restored.empty()) {
        spdlog::info("resumed {} sensors from {}", restored.size(),
                     options_.server.state_dir.string());
      }
    } catch (const std::exception& e) {
      last_error_ = e.what();
      spdlog::error("state not resumed: {}", e.what());
    }
  }
  // Every input is checked by the core; a peer sending garbage costs that sample only.
  sensor_map_reader_.on_sample([this](const dds::Sample<OccupancyGrid>& s) {
    guarded("local map", s.data.map_id, [&] {
      check_local_map(s.data);
      core_.on_local_map(s.data, now());
    });
  });
  scan_reader_.on_sample([this](const dds::Sample<LaserScan>& s) {
    guarded("scan", s.data.sensor_id, [&] {
      check_scan(s.data);
      core_.on_scan(s.data, now());
    });
  });
  motion_reader_.on_sample([this](const dds::Sample<MotionEvent>& s) {
    guarded("motion", s.data.sensor_id, [&] {
      if (s.data.sensor_id.empty()) throw std::invalid_argument("no sensor id");
      core_.on_motion(s.data, now());
    });
  });
  status_reader_.on_sample([this](const dds::Sample<NodeStatus>& s) {
    if (s.data.role != "sensor") return;
    guarded("status", s.data.node_id, [&] {
      if (s.data.node_id.empty()) throw std::invalid_argument("no node id");
      core_.on_status(s.data, now());
    });
  });
  robot_map_reader_.on_sample([this](const dds::Sample<OccupancyGrid>& s) {
    if (s.data.map_id != options_.server.robot_id) return;
    guarded("robot map", s.data.map_id, [&] {
      check_local_map(s.data);  // the same checks
      core_.on_robot_map(s.data, now());
      ++robot_maps_;
    });
  });
}

double FusionNode::now() const {
  return std::chrono::duration<double>(Clock::now() - started_).count();
}

void FusionNode::guarded(const char* what, const std::string& from,
                         const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    ++rejected_inputs_;
    last_error_ = std::string(what) + " from '" + from + "': " + e.what();
    spdlog::warn("rejected {}", last_error_);
  }
}

void FusionNode::step() {
  auto changed = core_.step(now());
  for (SensorPoseEstimate& e : changed) {
    e.header.stamp = Time::now();  // the core stamps its own clock (s since start)
    estimate_writer_.write(e);
    ++estimates_published_;
    state_dirty_ = true;
    const fusion::SensorRecord& r = core_.sensors().at(e.sensor_id);
    if (e.state == RegistrationState::kLocked && r.attempts == 0) {
      spdlog::info(
          "{}: locked at ({:.3f}, {:.3f}, {:.2f} deg) score {:.2f} overlap {:.2f} "
          "[resumed from the state]",
          e.sensor_id, e.pose.pose.x, e.pose.pose.y, e.pose.pose.theta * kDeg, e.fit_score,
          e.overlap);
    } else if (e.state == RegistrationState::kLocked) {
      spdlog::info(
          "{}: locked at ({:.3f}, {:.3f}, {:.2f} deg) score {:.2f} overlap {:.2f} "
          "[{}; search {:.1f} ms, icp {:.1f} ms]",
          e.sensor_id, e.pose.pose.x, e.pose.pose.y, e.pose.pose.theta * kDeg, e.fit_score,
          e.overlap, to_string(r.last_trigger), 1e3 * r.last_result.search_seconds,
          1e3 * r.last_result.icp_seconds);
    } else {
      spdlog::info("{}: {}{}", e.sensor_id, to_string(e.state),
                   r.attempts > 0 ? " (last try: " + r.last_result.detail + ")" : std::string());
    }
  }
}

void FusionNode::publish_global_map() {
  const uint64_t version = core_.robot_map_version() * 1000003ULL + estimates_published_;
  if (version == map_version_published_) return;
  auto g = core_.global_map(now());
  if (!g) return;
  g->header.stamp = Time::now();
  global_map_writer_.write(*g);
  ++global_maps_;
  map_version_published_ = version;
  state_dirty_ = true;
}

void FusionNode::save(bool force) {
  if (!state_dirty_ && !force) return;
  try {
    if (!options_.server.state_dir.empty())
      fusion::save_state(options_.server.state_dir, core_.snapshot());
    if (!options_.server.output_dir.empty()) {
      if (auto g = core_.global_map(now())) {
        fusion::write_global_map_files(options_.server.output_dir, *g, core_.sensors());
      }
    }
    state_dirty_ = false;
  } catch (const std::exception& e) {
    last_error_ = e.what();
    spdlog::error("saving: {}", e.what());
  }
}

void FusionNode::publish_status(bool force) {
  const auto t = Clock::now();
  if (!force && t < next_status_) return;
  next_status_ = t + app::period(options_.server.status_rate_hz);
  uint64_t locked = 0, searching = 0, displaced = 0;
  for (const auto& [id, r] : core_.sensors()) {
    locked += r.state == RegistrationState::kLocked;
    searching += r.state == RegistrationState::kSearching;
    displaced += r.state == RegistrationState::kDisplaced;
  }
  NodeStatus st;
  st.header = {Time::now(), ""};
  st.node_id = "fusion_server";
  st.role = "fusion";
  st.version = kVersion;
  st.vendor = std::string(dds::to_string(participant_.vendor()));
  st.uptime_s = now();
  st.health = last_error_.empty() ? HealthLevel::kOk : HealthLevel::kWarn;
  st.last_error = last_error_;
  st.counters = {{"sensors", core_.sensors().size()},
                 {"locked", locked},
                 {"searching", searching},
                 {"displaced", displaced},
                 {"registrations", core_.registrations()},
                 {"robot_maps", robot_maps_},
                 {"global_maps", global_maps_},
                 {"estimates_published", estimates_published_},
                 {"rejected_inputs", rejected_inputs_}};
  status_writer_.write(st);
}

void FusionNode::run(const std::atomic<bool>& stop) {
  spdlog::info("fusion_server: registering against robot '{}' on {} domain {}",
               options_.server.robot_id, dds::to_string(participant_.vendor()),
               options_.server.dds.domain);
  while (!stop.load()) {
    participant_.spin_once(50ms);
    const auto t = Clock::now();
    if (t >= next_step_) {
      next_step_ = t + app::period(options_.server.step_rate_hz);
      step();
    }
    if (t >= next_map_) {
      next_map_ = t + app::period(options_.server.global_map_rate_hz);
      publish_global_map();
    }
    if (t >= next_save_) {
      next_save_ = t + app::seconds(options_.server.save_period_s);
      save(false);
    }
    publish_status(false);
  }
  step();
  publish_global_map();
  publish_status(true);
  save(true);
  // Latched topics: late readers get them from this writer only while it lives.
  estimate_writer_.wait_for_acks(2s);
  global_map_writer_.wait_for_acks(2s);
  std::size_t locked = 0;
  for (const auto& [id, r] : core_.sensors()) locked += r.state == RegistrationState::kLocked;
  spdlog::info("fusion_server: stopped; {} of {} sensors locked, {} registrations", locked,
               core_.sensors().size(), core_.registrations());
}

}  // namespace sensornet::fusion_server

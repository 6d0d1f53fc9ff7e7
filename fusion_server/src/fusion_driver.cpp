#include "sensornet/fusion_server/fusion_driver.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "sensornet/fusion/fusion_state_store.hpp"
#include "sensornet/fusion/map_outputs.hpp"
#include "sensornet/version.hpp"

namespace sensornet::fusion_server {
namespace {

constexpr double kDeg = 180.0 / M_PI;

}  // namespace

FusionDriver::FusionDriver(const FusionServerOptions& options, DriverSetup setup, double now)
    : options_(options),
      setup_(std::move(setup)),
      core_(options.fusion),
      joining_(options.joining, options.server.robot_id),
      started_(now),
      next_step_(now),
      next_map_(now),
      next_status_(now),
      next_save_(now) {
  for (const auto& [id, guess] : options_.server.guesses) core_.set_guess(id, guess);
  if (setup_.resume && !options_.server.state_dir.empty()) resume(now);
}

void FusionDriver::resume(double now) {
  try {
    const fusion::LoadedState loaded = fusion::load_state(options_.server.state_dir);
    core_.restore(loaded.sensors, now);
    for (const fusion::FusionCore::Persisted& p : loaded.sensors) {
      if (!p.joint_pose || p.state != RegistrationState::kLocked) continue;
      joint_poses_[p.id] = *p.joint_pose;
      joint_edges_[p.id] = p.joint_edges;
    }
    if (!loaded.sensors.empty()) {
      spdlog::info("resumed {} sensors from {}", loaded.sensors.size(),
                   options_.server.state_dir.string());
    }
    for (const std::string& p : loaded.problems) spdlog::error("state: {}", p);
    if (!loaded.set_aside.empty())
      spdlog::warn("the damaged state files are kept in {}", loaded.set_aside.string());
    state_problems_ = loaded.problems.size();
    if (!loaded.problems.empty()) {
      last_error_ = "state: " + loaded.problems.front();
      if (loaded.problems.size() > 1)
        last_error_ += " (and " + std::to_string(loaded.problems.size() - 1) + " more)";
      if (!loaded.set_aside.empty()) last_error_ += "; kept in " + loaded.set_aside.string();
    }
  } catch (const std::exception& e) {
    ++state_problems_;
    last_error_ = e.what();
    spdlog::error("state not resumed: {}", e.what());
  }
}

void FusionDriver::guarded(const char* kind, const std::string& from,
                           const std::optional<validation::Rejection>& rejected,
                           const std::function<void()>& f) {
  if (rejected) {
    reject(kind, from, *rejected);
    return;
  }
  try {
    f();
  } catch (const std::exception& e) {
    // Past the checks, the core still refused it (a map it cannot use): the same account.
    reject(kind, from, {"input.unusable", e.what()});
  }
}

void FusionDriver::reject(const char* kind, const std::string& from,
                          const validation::Rejection& rejection) {
  rejections_.record(kind, from, rejection);
  last_error_ = rejections_.last();
}

// A sensor named as the robot (a topic remapped onto sensor/*, or the robot's own data on
// the sensors' topics) would become a sensor "robot" registered against its own map.
std::optional<validation::Rejection> FusionDriver::named_as_robot(const std::string& id) const {
  if (id != options_.server.robot_id) return std::nullopt;
  return validation::Rejection{
      "sensor.id", "a sensor named as the robot ('" + id +
                       "'; server.robot_id): a robot topic remapped onto the sensors'?"};
}

std::optional<validation::Rejection> FusionDriver::claim(const std::string& id, uint64_t publisher,
                                                         double now, bool sensor) {
  if (publisher == 0) return std::nullopt;
  auto& claims = sensor ? claims_ : robot_claims_;
  auto [it, first] = claims.try_emplace(id, Claim{publisher, now});
  Claim& c = it->second;
  if (first) {
    // When each peer was first heard: the scale bench reads discovery times off these.
    spdlog::info("{} {}: first heard (participant {:016x}; {} known)", sensor ? "sensor" : "robot",
                 id, publisher, claims.size());
  }
  if (first || c.publisher == publisher) {
    c.last_heard = now;
    return std::nullopt;
  }
  const double silent = now - c.last_heard;
  if (silent > options_.server.publisher_timeout_s) {
    spdlog::info("{} '{}': another publisher took the id over (the first silent for {:.1f} s)",
                 sensor ? "sensor" : "robot", id, silent);
    c = Claim{publisher, now};
    return std::nullopt;
  }
  std::string what = "two publishers send under this id at once (participants " +
                     fmt::format("{:016x} and {:016x}", c.publisher, publisher) +
                     "): the second is ignored while the first is heard from";
  if (sensor) core_.note_contradiction(id, what, now);
  return validation::Rejection{sensor ? "sensor.two_publishers" : "robot.two_publishers",
                               std::move(what)};
}

void FusionDriver::on_local_map(const OccupancyGrid& map, double now, uint64_t publisher) {
  auto bad = validation::check_map(map, options_.input);
  if (!bad) bad = named_as_robot(map.map_id);
  if (!bad) bad = claim(map.map_id, publisher, now, true);
  guarded("local map", map.map_id, bad, [&] { core_.on_local_map(map, now); });
}

void FusionDriver::on_scan(const LaserScan& scan, double now, uint64_t publisher) {
  auto bad = validation::check_scan(scan, options_.input);
  if (!bad) bad = named_as_robot(scan.sensor_id);
  if (!bad) bad = claim(scan.sensor_id, publisher, now, true);
  guarded("scan", scan.sensor_id, bad, [&] { core_.on_scan(scan, now); });
}

void FusionDriver::on_motion(const MotionEvent& event, double now, uint64_t publisher) {
  auto bad = validation::check_motion(event, options_.input);
  if (!bad) bad = named_as_robot(event.sensor_id);
  if (!bad) bad = claim(event.sensor_id, publisher, now, true);
  guarded("motion", event.sensor_id, bad, [&] { core_.on_motion(event, now); });
}

void FusionDriver::on_status(const NodeStatus& status, double now, uint64_t publisher) {
  if (status.role != "sensor") return;
  auto bad = validation::check_status(status);
  if (!bad) bad = named_as_robot(status.node_id);
  if (!bad) bad = claim(status.node_id, publisher, now, true);
  guarded("status", status.node_id, bad, [&] { core_.on_status(status, now); });
}

void FusionDriver::on_robot_map(const OccupancyGrid& map, double now, uint64_t publisher) {
  if (map.map_id != options_.server.robot_id) return;
  auto bad = validation::check_map(map, options_.input);
  if (!bad) bad = claim(map.map_id, publisher, now, false);
  guarded("robot map", map.map_id, bad, [&] {
    const uint64_t held = core_.robot_maps_held_back();
    core_.on_robot_map(map, now);
    ++robot_maps_;
    robot_map_stamp_ns_ = std::max(robot_map_stamp_ns_, map.header.stamp.nanoseconds());
    if (core_.robot_maps_held_back() > held) {
      // Once per run of contradicting maps at warn, the rest at debug; the status counts them.
      const bool first = !holding_back_;
      holding_back_ = true;
      last_error_ = "robot map held back: " + core_.robot_map_contradiction();
      if (first) {
        spdlog::warn(
            "robot map from '{}' held back: {}; locked sensors stand on the last one "
            "(taken after {} such maps in a row)",
            map.map_id, core_.robot_map_contradiction(), options_.fusion.contradicting_maps);
      } else {
        spdlog::debug("robot map held back: {}", core_.robot_map_contradiction());
      }
    } else if (holding_back_) {
      holding_back_ = false;
      spdlog::warn("robot map from '{}' taken after {} held back", map.map_id,
                   core_.robot_maps_held_back());
    }
  });
}

void FusionDriver::on_robot_graph(const RobotGraph& graph, double now, uint64_t publisher) {
  if (graph.robot_id != options_.server.robot_id) return;
  auto bad = validation::check_graph(graph, options_.input);
  if (!bad) bad = claim(graph.robot_id, publisher, now, false);
  guarded("robot graph", graph.robot_id, bad, [&] {
    joining_.on_graph(graph);
    ++robot_graphs_;
  });
}

void FusionDriver::on_robot_submap(const OccupancyGrid& submap, double now, uint64_t publisher) {
  if (!fusion::submap_node_of(submap.map_id, options_.server.robot_id)) return;
  auto bad = validation::check_map(submap, options_.input);
  if (!bad) bad = claim(options_.server.robot_id, publisher, now, false);
  guarded("robot submap", submap.map_id, bad, [&] {
    joining_.on_submap(submap);
    ++robot_submaps_;
  });
}

void FusionDriver::log_attempts() const {
  // State changes are logged at info; the tries between them (a searching sensor's
  // rejections, a lock's refinements) only here, so a lock that never comes can be read.
  if (!spdlog::should_log(spdlog::level::debug)) return;
  for (const std::string& id : core_.attempted()) {
    const fusion::SensorRecord& r = core_.sensors().at(id);
    const fusion::RegistrationResult& x = r.last_result;
    if (x.accepted) {
      spdlog::debug(
          "{}: {} try on robot map {}: passed at ({:.3f}, {:.3f}, {:.2f} deg) score "
          "{:.2f} overlap {:.2f}",
          id, to_string(r.last_trigger), core_.robot_map_version(), x.pose.x, x.pose.y,
          x.pose.theta * kDeg, x.search_score, x.overlap);
    } else {
      spdlog::debug("{}: {} try on robot map {}: rejected ({})", id, to_string(r.last_trigger),
                    core_.robot_map_version(), x.detail);
    }
  }
}

void FusionDriver::step(double now, const Time& stamp, FusionOutputs& out) {
  std::vector<SensorPoseEstimate> changed = core_.step(now);
  log_attempts();
  for (SensorPoseEstimate& e : changed) {
    e.header.stamp = stamp;  // the core stamps its own clock (s since start)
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
          "[{}: {}; search {:.1f} ms, icp {:.1f} ms]",
          e.sensor_id, e.pose.pose.x, e.pose.pose.y, e.pose.pose.theta * kDeg, e.fit_score,
          e.overlap, to_string(r.last_trigger), r.reason, 1e3 * r.last_result.search_seconds,
          1e3 * r.last_result.icp_seconds);
    } else {
      spdlog::info("{}: {}{}", e.sensor_id, to_string(e.state),
                   r.reason.empty() ? std::string() : " (" + r.reason + ")");
    }
    if (e.state == RegistrationState::kLocked) {
      place_jointly(e);
    } else {
      joint_poses_.erase(e.sensor_id);
      joint_edges_.erase(e.sensor_id);
    }
    out.estimates.push_back(std::move(e));
  }
}

void FusionDriver::place_jointly(SensorPoseEstimate& e) const {
  const auto it = joint_poses_.find(e.sensor_id);
  if (it == joint_poses_.end()) return;
  e.pose.pose = it->second;
  e.reason += fmt::format("; joint pose: {} submap matches", joint_edges_.at(e.sensor_id));
}

std::vector<fusion::JointSensor> FusionDriver::locked_sensors() const {
  std::vector<fusion::JointSensor> locked;
  for (const auto& [id, r] : core_.sensors()) {
    const OccupancyGrid* m = r.map_for_use();
    if (r.state != RegistrationState::kLocked || !r.has_estimate || m == nullptr) continue;
    locked.push_back({id, r.estimate.pose, m});
  }
  return locked;
}

bool FusionDriver::join(double now, const Time& stamp, FusionOutputs& out, bool wait) {
  std::optional<fusion::JoinedMaps> j;
  try {
    if (joining_.running()) {
      j = joining_.poll(wait);
    } else {
      const std::vector<fusion::JointSensor> locked = locked_sensors();
      std::vector<std::string> ids;
      for (const fusion::JointSensor& s : locked) ids.push_back(s.id);
      if (!joining_.due(now, ids)) return false;
      if (setup_.join_in_background && !wait) {
        joining_.start(now, locked);  // its result at a later global map
        return false;
      }
      j = joining_.solve(now, locked);
    }
  } catch (const std::exception& e) {
    last_error_ = std::string("joint solve: ") + e.what();
    spdlog::warn("joint solve failed: {}; the global map stays as it was", e.what());
    return false;
  }
  if (!j) return false;
  joined_robot_map_ = std::move(j->robot_map);
  joint_poses_.clear();
  joint_edges_.clear();
  for (const auto& [id, s] : j->sensors) {
    if (s.edges == 0) continue;  // a leaf or unmatched: its registration stands
    // A solve that ran in the background may have been overtaken by a relocation.
    const auto r = core_.sensors().find(id);
    if (r == core_.sensors().end() || r->second.state != RegistrationState::kLocked) continue;
    joint_poses_[id] = s.pose;
    joint_edges_[id] = s.edges;
  }
  spdlog::info(
      "joint solve of graph revision {}: {} submaps, {} of {} locked sensors placed ({} "
      "sensor edges of {} matches tried; {:.2f} s{})",
      j->revision, j->submaps, joint_poses_.size(), j->sensors.size(), j->sensor_edges,
      j->matches_tried, j->seconds, setup_.join_in_background ? ", in the background" : "");
  for (const auto& [id, pose] : joint_poses_) {
    SensorPoseEstimate e = core_.estimate_of(core_.sensors().at(id), now);
    e.header.stamp = stamp;
    place_jointly(e);
    ++estimates_published_;
    out.estimates.push_back(std::move(e));
  }
  state_dirty_ = true;
  return true;
}

std::optional<OccupancyGrid> FusionDriver::make_global_map(double now) const {
  if (!joined_robot_map_) return core_.global_map(now);
  // The submaps at the joint poses, with every locked sensor where the solve put it (or
  // where its registration did, for one the solve did not place).
  std::vector<fusion::PlacedMap> placed;
  for (const fusion::JointSensor& s : locked_sensors()) {
    const auto it = joint_poses_.find(s.id);
    placed.push_back({s.local_map, it != joint_poses_.end() ? it->second : s.estimate, 1.0});
  }
  OccupancyGrid g = fusion::join_maps(*joined_robot_map_, placed, options_.fusion.join);
  g.header.frame_id =
      joined_robot_map_->header.frame_id.empty() ? "map" : joined_robot_map_->header.frame_id;
  return g;
}

void FusionDriver::global_map(double now, const Time& stamp, FusionOutputs& out, bool wait) {
  // A new robot map, a new estimate or a joint solve changes the joined map; nothing else
  // does.
  const bool joined = join(now, stamp, out, wait);
  const uint64_t version = core_.robot_map_version() * 1000003ULL + estimates_published_;
  if (!joined && version == map_version_published_) return;
  std::optional<OccupancyGrid> g = make_global_map(now);
  if (!g) return;
  g->header.stamp = stamp;
  out.global_map = std::move(g);
  ++global_maps_;
  map_version_published_ = version;
  state_dirty_ = true;
}

void FusionDriver::status(double now, const Time& stamp, FusionOutputs& out) {
  uint64_t locked = 0, searching = 0, displaced = 0;
  for (const auto& [id, r] : core_.sensors()) {
    locked += r.state == RegistrationState::kLocked;
    searching += r.state == RegistrationState::kSearching;
    displaced += r.state == RegistrationState::kDisplaced;
  }
  NodeStatus& st = out.status.emplace();
  st.header = {stamp, ""};
  st.node_id = "fusion_server";
  st.role = "fusion";
  st.version = kVersion;
  st.vendor = setup_.vendor;
  st.uptime_s = now - started_;
  st.health = last_error_.empty() ? HealthLevel::kOk : HealthLevel::kWarn;
  st.last_error = last_error_;
  st.counters = {{"sensors", core_.sensors().size()},
                 {"locked", locked},
                 {"searching", searching},
                 {"displaced", displaced},
                 {"registrations", core_.registrations()},
                 {"robot_maps", robot_maps_},
                 // The robot map topic keeps only the newest sample, so a count can fall
                 // short of the robot's; the newest stamp says whether the last one came.
                 {"robot_map_stamp_ms", static_cast<uint64_t>(robot_map_stamp_ns_ / 1'000'000)},
                 {"global_maps", global_maps_},
                 {"estimates_published", estimates_published_},
                 {"robot_maps_held_back", core_.robot_maps_held_back()},
                 {"robot_graphs", robot_graphs_},
                 {"robot_submaps", robot_submaps_},
                 {"joint_solves", joining_.solves()},
                 {"joint_placed", joint_poses_.size()},
                 {"joint_submaps_missing", joining_.missing_submaps()},
                 {"state_problems", state_problems_}};
  const auto& by_trigger = core_.registrations_by_trigger();
  for (std::size_t k = 1; k < by_trigger.size(); ++k) {
    st.counters.push_back(
        {"registrations." + std::string(fusion::to_string(static_cast<fusion::Trigger>(k))),
         by_trigger[k]});
  }
  rejections_.append_counters(st.counters);
}

FusionOutputs FusionDriver::tick(double now, const Time& stamp) {
  FusionOutputs out;
  // A new robot map is registered on at once, not at the next step: a replay faster than
  // life (or a robot working off a backlog) sends its maps closer together than the step
  // period, and a step that skipped some would register on other maps than a live run.
  if (now >= next_step_ || core_.robot_map_version() != stepped_robot_version_) {
    next_step_ = now + 1.0 / options_.server.step_rate_hz;
    stepped_robot_version_ = core_.robot_map_version();
    step(now, stamp, out);
  }
  if (now >= next_map_) {
    next_map_ = now + 1.0 / options_.server.global_map_rate_hz;
    global_map(now, stamp, out);
  }
  if (setup_.save_periodically && now >= next_save_) {
    next_save_ = now + options_.server.save_period_s;
    if (state_dirty_) save(now);
  }
  if (now >= next_status_) {
    next_status_ = now + 1.0 / options_.server.status_rate_hz;
    status(now, stamp, out);
  }
  return out;
}

double FusionDriver::next_due() const {
  const double due = std::min({next_step_, next_map_, next_status_});
  return setup_.save_periodically ? std::min(due, next_save_) : due;
}

FusionOutputs FusionDriver::finish(double now, const Time& stamp) {
  FusionOutputs out;
  core_.refine_locked(now);
  log_attempts();
  step(now, stamp, out);
  global_map(now, stamp, out, /*wait=*/true);  // a solve in the background finishes first
  status(now, stamp, out);
  save(now);
  return out;
}

void FusionDriver::save(double now) {
  try {
    if (!options_.server.state_dir.empty()) {
      std::vector<fusion::FusionCore::Persisted> state = core_.snapshot();
      for (fusion::FusionCore::Persisted& p : state) {
        const auto it = joint_poses_.find(p.id);
        if (it == joint_poses_.end()) continue;
        p.joint_pose = it->second;
        p.joint_edges = joint_edges_.at(p.id);
      }
      fusion::save_state(options_.server.state_dir, state);
    }
    if (!options_.server.output_dir.empty()) {
      if (auto g = make_global_map(now)) {  // the one published, joined or not
        // The sensors drawn where they are published.
        std::map<std::string, fusion::SensorRecord> drawn;
        for (const auto& [id, r] : core_.sensors()) {
          fusion::SensorRecord& d = drawn[id];
          d.id = id;
          d.state = r.state;
          d.has_estimate = r.has_estimate;
          d.estimate = r.estimate;
          const auto it = joint_poses_.find(id);
          if (it != joint_poses_.end()) d.estimate.pose = it->second;
        }
        fusion::write_global_map_files(options_.server.output_dir, *g, drawn);
      }
    }
    state_dirty_ = false;
    save_error_.clear();
  } catch (const std::exception& e) {
    last_error_ = save_error_ = e.what();
    spdlog::error("saving: {}", e.what());
  }
}

}  // namespace sensornet::fusion_server

#include "sensornet/scenario/scenario_runner.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

#include "scenario_recorder.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/eval/metrics.hpp"
#include "sensornet/fusion/joint_graph.hpp"
#include "sensornet/fusion/map_joiner.hpp"
#include "sensornet/fusion/map_outputs.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/io/atomic_file.hpp"
#include "sensornet/registration/global_search.hpp"
#include "sensornet/registration/icp.hpp"
#include "sensornet/robot_node/slam_pipeline.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/sensor_node/local_mapper.hpp"
#include "sensornet/sim/simulated_lidar.hpp"
#include "sensornet/slam/fastslam.hpp"

namespace sensornet::scenario {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// splitmix64: a sensor's noise seed from the scenario seed and its index, so adding a
// sensor does not change the others' noise.
uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr double kRobotRadius = 0.25;  // m: a Pioneer 3-DX seen by the fixed sensors

// The robot's body in a fixed sensor's scan: the nearer of the wall and the disc wins.
void add_robot(LaserScan& scan, const Pose2D& sensor, const Point2D& robot) {
  const Point2D c = geometry::transform(geometry::inverse(sensor), robot);
  const double d2 = c.x * c.x + c.y * c.y;
  if (d2 > static_cast<double>(scan.range_max) * static_cast<double>(scan.range_max)) return;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = static_cast<double>(scan.angle_min) +
                     static_cast<double>(i) * static_cast<double>(scan.angle_increment);
    const double ux = std::cos(a), uy = std::sin(a);
    const double along = c.x * ux + c.y * uy;
    if (along <= 0.0) continue;
    const double off2 = d2 - along * along;
    if (off2 > kRobotRadius * kRobotRadius) continue;
    const double hit = along - std::sqrt(kRobotRadius * kRobotRadius - off2);
    const double r = static_cast<double>(scan.ranges[i]);
    if (hit > static_cast<double>(scan.range_min) && (!std::isfinite(r) || hit < r))
      scan.ranges[i] = static_cast<float>(hit);
  }
}

struct FixedSensor {
  SensorSpec spec;
  sim::SimulatedLidar lidar;
  sensor_node::LocalMapper mapper;
};

slam::FastSlamOptions slam_options(const ScenarioSpec& spec) {
  slam::FastSlamOptions o;
  o.particles = static_cast<int>(spec.run.robot_particles);
  o.seed = spec.robot.seed;
  o.use_sensor_maps = spec.run.robot_uses_sensor_maps;
  return o;
}

robot_node::BackendSection backend_section(const ScenarioSpec& spec) {
  robot_node::BackendSection b;
  b.enabled = spec.run.robot_backend;
  if (!spec.run.robot_loop_closure) {
    b.options.closure_search_travel = std::numeric_limits<double>::max();
  }
  return b;
}

// The back end's graph with the locked sensors in it, solved (fusion/joint_graph.hpp).
JointOutcome solve_joint(const backend::SubmapBackend& back, const fusion::FusionCore& core,
                         std::map<std::string, fusion::JointSensorResult>& sensors) {
  JointOutcome out;
  std::vector<fusion::JointSubmap> submaps;
  out.submaps = back.finished_submap_count();
  for (std::size_t i = 0; i < out.submaps; ++i) {
    submaps.push_back({back.submap_node(i), std::make_shared<OccupancyGrid>(back.submap_grid(i))});
  }
  std::vector<fusion::JointSensor> locked;
  for (const auto& [id, r] : core.sensors()) {
    const OccupancyGrid* m = r.map_for_use();
    if (r.state == RegistrationState::kLocked && m != nullptr)
      locked.push_back({id, r.estimate.pose, m});
  }
  fusion::JointGraph joint;
  const fusion::JointResult j = joint.solve(back.graph(), submaps, locked);
  out.sensor_edges = j.sensor_edges;
  out.matches_tried = j.matches_tried;
  out.match_s = j.match_seconds;
  out.solve_s = j.summary.seconds;
  out.solver_iterations = j.summary.iterations;
  out.trajectory = back.trajectory(j.node_poses);
  OccupancyGrid robot_map = back.map(j.node_poses);
  robot_map.map_id = "robot";
  std::vector<fusion::PlacedMap> placed;
  for (const fusion::JointSensor& s : locked)
    placed.push_back({s.local_map, j.sensors.at(s.id).pose});
  out.global_map = fusion::join_maps(robot_map, placed);
  sensors = j.sensors;
  return out;
}

}  // namespace

ScenarioResult run_scenario(const ScenarioSpec& spec, const RunnerOptions& options) {
  const auto wall_start = Clock::now();
  const OccupancyGrid truth_grid = world_grid(spec);
  const auto world = std::make_shared<sim::World>(truth_grid);
  validate_scenario(spec, *world);
  check_run(spec);

  robot_sim::SimRobotOptions ro = robot_options(spec, world);
  if (!ro.trajectory.empty()) {
    // A log's path is driven through its poses like a differential drive (turn on the
    // spot, then straight). Followed verbatim, poses ~3 s apart (Intel: 910 in 44 min)
    // make the robot slide sideways between them, and the odometry model of Probabilistic
    // Robotics then draws rotation noise in proportion to that fictitious rot1: at 50 Hz
    // it turned the heading by radians within a minute, and FastSLAM with it.
    const std::vector<TimedPose2D> path = std::move(ro.trajectory);
    ro.trajectory.clear();
    ro.waypoints.push_back({path.front().pose.x, path.front().pose.y});
    for (const TimedPose2D& p : path) {
      const Point2D& last = ro.waypoints.back();
      if (std::hypot(p.pose.x - last.x, p.pose.y - last.y) >= 0.05)
        ro.waypoints.push_back({p.pose.x, p.pose.y});
    }
    ro.initial_heading = path.front().pose.theta;
  }
  // FastSLAM steps every 0.5 m of travel: at 0.5 m/s, 10 Hz gives it plenty, and each scan
  // costs a 1081-beam ray cast.
  ro.scan_every = 4;
  robot_sim::SimulatedRobot robot(ro);
  robot_node::SlamPipeline slam(slam_options(spec), backend_section(spec));
  // The back end renders its map from every scan: once per answer, not per registration.
  std::optional<OccupancyGrid> robot_map;
  uint64_t robot_map_revision = 0;
  auto current_robot_map = [&]() -> const OccupancyGrid& {
    if (!robot_map || slam.revision() != robot_map_revision) {
      robot_map = slam.map();
      robot_map_revision = slam.revision();
    }
    return *robot_map;
  };
  // The particle filter has a map after its first step, the back end after its first scan.
  auto robot_has_map = [&] {
    return spec.run.robot_backend ? slam.stats().scans > 0 : slam.stats().steps > 0;
  };
  fusion::FusionCore core;

  std::vector<FixedSensor> sensors;
  for (std::size_t i = 0; i < spec.sensors.size(); ++i) {
    const SensorSpec& s = spec.sensors[i];
    sensor_node::LocalMapperOptions mo;
    mo.sensor_id = s.id;
    sensors.push_back(
        {s,
         sim::SimulatedLidar(world, device_model(s.model), mix(spec.robot.seed * 1000 + i),
                             {.sensor_id = s.id, .frame_id = s.id}),
         sensor_node::LocalMapper(mo)});
    if (s.guess) core.set_guess(s.id, *s.guess);
  }

  ScenarioResult result;
  const double start = robot.start_time().seconds();
  std::optional<io::TemporaryPath> record_file;
  std::optional<ScenarioRecorder> recorder;
  if (!options.record.empty()) {
    if (spec.run.max_wall_time_s) {
      throw config::ConfigError(spec.source.string() +
                                ": run.max_wall_time_s: a recording must not depend on the wall "
                                "clock; drop it (or use run.end_time_s)");
    }
    std::vector<std::string> ids;
    for (const FixedSensor& f : sensors) ids.push_back(f.spec.id);
    record_file.emplace(options.record);
    recorder.emplace(record_file->path(), std::move(ids), start);
  }
  const double end =
      spec.run.end_time_s ? start + *spec.run.end_time_s : robot.end_time().seconds();
  double next_sensor_scan = start;
  double next_registration = start + spec.run.registration_period_s;
  double next_progress = 0.0;
  std::map<std::string, uint64_t> attempts_seen;
  std::map<std::string, Pose2D> truth_of;
  for (const FixedSensor& f : sensors) truth_of[f.spec.id] = f.spec.pose;

  // Odometry at a scan's stamp: scans wait for the odometry event after them, then the
  // pose is interpolated between the two events around the stamp.
  std::optional<TimedPose2D> last_odom;
  std::deque<robot_sim::RobotStep> pending_scans;

  auto register_now = [&](double t) {
    const auto t0 = Clock::now();
    OccupancyGrid map = spec.run.register_against_world ? truth_grid : current_robot_map();
    map.map_id = "robot";
    map.header.frame_id = "map";
    for (FixedSensor& f : sensors) {
      OccupancyGrid local = f.mapper.map_message(Time::from_seconds(t));
      core.on_local_map(local, t);
    }
    core.on_robot_map(map, t);
    const auto changed = core.step(t);
    if (spec.run.robot_uses_sensor_maps && !changed.empty()) {
      std::vector<slam::PlacedSensorMap> placed;
      for (const auto& [id, r] : core.sensors()) {
        const OccupancyGrid* m = r.map_for_use();
        if (r.state == RegistrationState::kLocked && m != nullptr)
          placed.push_back({*m, r.estimate.pose});
      }
      slam.set_sensor_evidence(placed.empty() ? nullptr
                                              : std::make_shared<slam::SensorEvidence>(
                                                    slam.front_end().options().map, placed));
    }
    for (const auto& [id, r] : core.sensors()) {
      uint64_t& seen = attempts_seen[id];
      if (r.attempts == seen) continue;
      seen = r.attempts;
      AttemptRecord a;
      a.t = t - start;
      a.sensor = id;
      a.trigger = std::string(fusion::to_string(r.last_trigger));
      a.state_after = std::string(to_string(r.state));
      a.result = r.last_result;
      a.truth = truth_of.at(id);
      result.attempts.push_back(std::move(a));
      result.search_ms.push_back(1e3 * r.last_result.search_seconds);
      result.icp_ms.push_back(1e3 * r.last_result.icp_seconds);
      result.registration_ms.push_back(1e3 *
                                       (r.last_result.search_seconds + r.last_result.icp_seconds));
    }
    result.fusion_s += since(t0);
  };

  auto scan_sensors = [&](double t, const Pose2D& robot_pose) {
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < sensors.size(); ++i) {
      FixedSensor& f = sensors[i];
      LaserScan scan = f.lidar.scan_at(f.spec.pose, Time::from_seconds(t));
      add_robot(scan, f.spec.pose, {robot_pose.x, robot_pose.y});
      const sensor_node::ScanResult r = f.mapper.process(scan);
      if (recorder) recorder->sensor_scan(i, t, scan, r, f.mapper);
      ++result.sensor_scans;
      const auto tf = Clock::now();
      if (r.motion) {
        ++result.motion_events;
        core.on_motion(*r.motion, t);
      }
      core.on_scan(scan, t);
      result.fusion_s += since(tf);
    }
    result.sensors_s += since(t0);
  };

  while (auto step = robot.next()) {
    const double t = step->stamp.seconds();
    if (t > end) break;
    if (recorder) recorder->robot_step(*step, robot);
    if (step->kind == robot_sim::StepKind::kScan) {
      pending_scans.push_back(std::move(*step));
    } else {
      const TimedPose2D odom{step->stamp, step->odom.pose.pose};
      while (!pending_scans.empty() && pending_scans.front().stamp <= odom.stamp) {
        const robot_sim::RobotStep& s = pending_scans.front();
        Pose2D at = odom.pose;
        if (last_odom && odom.stamp > last_odom->stamp) {
          const double f = (s.stamp.seconds() - last_odom->stamp.seconds()) /
                           (odom.stamp.seconds() - last_odom->stamp.seconds());
          at = geometry::interpolate(last_odom->pose, odom.pose, std::clamp(f, 0.0, 1.0));
        }
        const auto t0 = Clock::now();
        slam.add_scan(s.scan, at);
        result.slam_s += since(t0);
        ++result.robot_scans;
        result.truth.push_back({s.stamp, s.true_pose});
        pending_scans.pop_front();
      }
      last_odom = odom;
    }
    while (t >= next_sensor_scan) {
      scan_sensors(next_sensor_scan, robot.true_pose_at(Time::from_seconds(next_sensor_scan)));
      next_sensor_scan += spec.run.sensor_scan_period_s;
    }
    if (t >= next_registration && robot_has_map()) {
      register_now(t);
      next_registration = t + spec.run.registration_period_s;
    }
    if (recorder) recorder->flush();
    if (options.progress && robot.progress() >= next_progress) {
      next_progress = robot.progress() + 0.01;
      std::size_t locked = 0;
      for (const auto& [id, r] : core.sensors()) locked += r.state == RegistrationState::kLocked;
      std::ostringstream line;
      line << "t " << std::fixed << std::setprecision(0) << t - start << " s, "
           << slam.stats().steps << " SLAM steps, " << locked << "/" << sensors.size()
           << " sensors locked, " << core.registrations() << " registrations";
      options.progress(robot.progress(), line.str());
    }
    if (spec.run.max_wall_time_s && since(wall_start) > *spec.run.max_wall_time_s) break;
    if (options.stop != nullptr && options.stop->load()) {
      result.interrupted = true;
      break;
    }
  }
  result.simulated_s = (last_odom ? last_odom->stamp.seconds() : start) - start;
  if (recorder) {
    std::vector<sensor_node::LocalMapper*> mappers;
    for (FixedSensor& f : sensors) mappers.push_back(&f.mapper);
    recorder->finish(start + result.simulated_s, mappers, robot);
    record_file->commit();
    result.recorded_messages = recorder->messages();
  }
  // The final map: the back end's last optimisation, one last round, then the locked
  // sensors refined against it.
  slam.finish();
  // A run stopped before the robot had a map (a signal at the start) has no round to make.
  const bool mapped = robot_has_map();
  if (mapped) register_now(start + result.simulated_s + spec.run.registration_period_s);

  std::map<std::string, fusion::JointSensorResult> joint_sensors;
  if (spec.run.joint_graph && mapped) {
    const auto t0 = Clock::now();
    result.joint = solve_joint(*slam.back_end(), core, joint_sensors);
    result.fusion_s += since(t0);
  }
  // The SLAM's path has one pose per scan: the truth list was filled in the same order.
  result.trajectory = slam.trajectory();
  result.robot_map = current_robot_map();
  result.robot_map.map_id = "robot";
  if (auto global = core.global_map(start + result.simulated_s)) result.global_map = *global;
  const std::vector<Point2D> robot_walls = registration::occupied_points(result.robot_map);
  for (const FixedSensor& f : sensors) {
    const fusion::SensorRecord& r = core.sensors().at(f.spec.id);
    SensorOutcome o;
    o.id = f.spec.id;
    o.truth = f.spec.pose;
    o.guess = f.spec.guess;
    o.state = r.state;
    o.attempts = r.attempts;
    o.last = r.last_result;
    if (r.has_estimate) {
      o.estimate = r.estimate.pose;
      o.position_error = std::hypot(r.estimate.pose.x - o.truth.x, r.estimate.pose.y - o.truth.y);
      o.heading_error = std::abs(geometry::wrap_angle(r.estimate.pose.theta - o.truth.theta));
    }
    if (r.locked_at) o.locked_after_s = *r.locked_at - start;
    if (o.guess && r.local_map) {
      registration::IcpOptions icp;
      icp.metric = registration::IcpMetric::kPointToPoint;
      icp.kernel = registration::RobustKernel::kNone;
      icp.trim_fraction = 1.0;
      const registration::IcpResult b = registration::icp_point_to_line(
          registration::occupied_points(*r.local_map), robot_walls, *o.guess, icp);
      o.baseline = b.pose;
      o.baseline_position_error = std::hypot(b.pose.x - o.truth.x, b.pose.y - o.truth.y);
      o.baseline_heading_error = std::abs(geometry::wrap_angle(b.pose.theta - o.truth.theta));
    }
    if (!r.last_result.accepted) o.last_rejection = r.last_result.detail;
    o.reason = r.reason;
    o.unlocks = r.unlocks;
    if (const auto it = joint_sensors.find(f.spec.id); it != joint_sensors.end()) {
      o.joint = it->second;
      o.joint_position_error = std::hypot(o.joint->pose.x - o.truth.x, o.joint->pose.y - o.truth.y);
      o.joint_heading_error = std::abs(geometry::wrap_angle(o.joint->pose.theta - o.truth.theta));
    }
    result.sensors.push_back(std::move(o));
  }
  result.wall_s = since(wall_start);
  return result;
}

namespace {

nlohmann::json stats(std::vector<double> v) {
  if (v.empty()) return {{"count", 0}};
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  return {{"count", v.size()},
          {"mean", sum / static_cast<double>(v.size())},
          {"median", v[v.size() / 2]},
          {"p95", v[std::min(v.size() - 1, v.size() * 95 / 100)]},
          {"max", v.back()}};
}

nlohmann::json pose_json(const Pose2D& p) { return {p.x, p.y, p.theta}; }

void write_trajectory(const std::filesystem::path& file, const std::vector<TimedPose2D>& path) {
  io::write_file(file, [&](std::ostream& traj) {
    traj << std::setprecision(9);
    for (const TimedPose2D& p : path)
      traj << p.stamp.seconds() << ' ' << p.pose.x << ' ' << p.pose.y << ' ' << p.pose.theta
           << '\n';
  });
}

// The robot's path against the truth (one pose per scan in both, in the same order).
nlohmann::json robot_figures(const std::vector<TimedPose2D>& path,
                             const std::vector<TimedPose2D>& truth) {
  std::vector<eval::StampedPose> est, ref;
  const std::size_t n = std::min(path.size(), truth.size());
  for (std::size_t i = 0; i < n; ++i) {
    const TimedPose2D& e = path[i];
    const TimedPose2D& r = truth[i];
    est.push_back({e.stamp.seconds(), e.pose.x, e.pose.y, e.pose.theta});
    ref.push_back({r.stamp.seconds(), r.pose.x, r.pose.y, r.pose.theta});
  }
  nlohmann::json robot = {{"scans", path.size()}};
  if (n >= 3) {
    const eval::AteResult ate = eval::compute_ate(est, ref);
    robot["ate_rmse_m"] = ate.rmse;
    robot["ate_max_m"] = ate.max;
    robot["unaligned_rmse_m"] = ate.unaligned_rmse;
  }
  return robot;
}

// Mean and max of `v`, null when empty.
nlohmann::json mean_max(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  double sum = 0.0, mx = 0.0;
  for (double x : v) {
    sum += x;
    mx = std::max(mx, x);
  }
  return {{"mean", sum / static_cast<double>(v.size())}, {"max", mx}};
}

// Issue 13's rules for a locked sensor: wrong beyond 0.3 m or 5 deg, good within 50 mm and 1 deg.
bool wrong_lock(double position_error, double heading_error) {
  return position_error > 0.3 || heading_error > 5.0 * M_PI / 180.0;
}
bool good_lock(double position_error, double heading_error) {
  return position_error <= 0.05 && heading_error <= M_PI / 180.0;
}

}  // namespace

void write_scenario_outputs(const std::filesystem::path& dir, const ScenarioSpec& spec,
                            const ScenarioResult& result) {
  std::filesystem::create_directories(dir);
  io::write_file(dir / "sensors.csv", [&](std::ostream& csv) {
    csv << "id,true_x,true_y,true_theta,est_x,est_y,est_theta,state,locked_after_s\n";
    csv << std::setprecision(9);
    for (const SensorOutcome& s : result.sensors) {
      csv << s.id << ',' << s.truth.x << ',' << s.truth.y << ',' << s.truth.theta << ',';
      if (s.estimate) {
        csv << s.estimate->x << ',' << s.estimate->y << ',' << s.estimate->theta << ',';
      } else {
        csv << ",,,";
      }
      csv << to_string(s.state) << ',';
      if (s.locked_after_s) csv << *s.locked_after_s;
      csv << '\n';
    }
  });
  write_trajectory(dir / "trajectory.txt", result.trajectory);
  io::write_file(dir / "registrations.jsonl", [&](std::ostream& log) {
    for (const AttemptRecord& a : result.attempts) {
      const fusion::RegistrationResult& r = a.result;
      auto error = [&](const Pose2D& p) {
        return nlohmann::json{
            std::hypot(p.x - a.truth.x, p.y - a.truth.y),
            std::abs(geometry::wrap_angle(p.theta - a.truth.theta)) * 180.0 / M_PI};
      };
      log << nlohmann::json{{"t", a.t},
                            {"sensor", a.sensor},
                            {"trigger", a.trigger},
                            {"state", a.state_after},
                            {"accepted", r.accepted},
                            {"reason", std::string(fusion::to_string(r.reason))},
                            {"detail", r.detail},
                            {"pose", pose_json(r.pose)},
                            {"error_m_deg", error(r.pose)},
                            {"search_error_m_deg", error(r.search_pose)},
                            {"search_score", r.search_score},
                            {"second_score", r.second_score},
                            {"overlap", r.overlap},
                            {"unmapped", r.unmapped},
                            {"walls_in_free", r.walls_in_free},
                            {"seen_through", r.seen_through},
                            {"rms_m", r.rms},
                            {"degeneracy", r.degeneracy},
                            {"slide_m", r.slide},
                            {"points", r.points}}
                 .dump()
          << '\n';
    }
  });
  std::map<std::string, fusion::SensorRecord> drawn;
  for (const SensorOutcome& s : result.sensors) {
    if (!s.estimate) continue;
    fusion::SensorRecord r;
    r.id = s.id;
    r.state = s.state;
    r.has_estimate = true;
    r.estimate.pose = *s.estimate;
    drawn[s.id] = std::move(r);
  }
  // None before the fusion core's first robot map (a run stopped at its start).
  if (result.global_map.width > 0) fusion::write_global_map_files(dir, result.global_map, drawn);
  // The map the sensors were registered against, apart: a wrong lock is read off it.
  if (result.robot_map.width > 0)
    fusion::write_global_map_files(dir, result.robot_map, drawn, "robot_map");
  if (result.joint) {
    for (const SensorOutcome& s : result.sensors) {
      if (s.joint) drawn[s.id].estimate.pose = s.joint->pose;
    }
    fusion::write_global_map_files(dir, result.joint->global_map, drawn, "joint_global");
    write_trajectory(dir / "joint_trajectory.txt", result.joint->trajectory);
  }

  nlohmann::json sensors = nlohmann::json::array();
  std::vector<double> locked_errors, locked_heading, baseline_errors, baseline_heading;
  std::vector<double> joint_errors, joint_heading;
  std::size_t locked = 0, wrong = 0, good = 0, joint_wrong = 0, joint_good = 0;
  for (const SensorOutcome& s : result.sensors) {
    nlohmann::json j = {{"id", s.id},
                        {"state", std::string(to_string(s.state))},
                        {"truth", pose_json(s.truth)},
                        {"attempts", s.attempts},
                        {"reason", s.reason},
                        {"unlocks", s.unlocks}};
    if (s.guess) j["guess"] = pose_json(*s.guess);
    if (s.estimate) {
      j["estimate"] = pose_json(*s.estimate);
      j["position_error_m"] = s.position_error;
      j["heading_error_deg"] = s.heading_error * 180.0 / M_PI;
    }
    if (s.locked_after_s) j["locked_after_s"] = *s.locked_after_s;
    if (s.baseline) {
      j["baseline_point_to_point_icp"] = {
          {"pose", pose_json(*s.baseline)},
          {"position_error_m", s.baseline_position_error},
          {"heading_error_deg", s.baseline_heading_error * 180.0 / M_PI}};
    }
    j["last_registration"] = {
        {"accepted", s.last.accepted},
        {"search_pose", pose_json(s.last.search_pose)},
        {"search_error_m",
         std::hypot(s.last.search_pose.x - s.truth.x, s.last.search_pose.y - s.truth.y)},
        {"search_heading_error_deg",
         std::abs(geometry::wrap_angle(s.last.search_pose.theta - s.truth.theta)) * 180.0 / M_PI},
        {"search_score", s.last.search_score},
        {"second_score", s.last.second_score},
        {"overlap", s.last.overlap},
        {"rms_m", s.last.rms},
        {"degeneracy", s.last.degeneracy},
        {"icp_iterations", s.last.icp_iterations},
        {"icp_converged", s.last.icp_converged},
        {"points", s.last.points}};
    if (!s.last_rejection.empty()) j["last_rejection"] = s.last_rejection;
    if (s.joint) {
      j["joint"] = {{"estimate", pose_json(s.joint->pose)},
                    {"position_error_m", s.joint_position_error},
                    {"heading_error_deg", s.joint_heading_error * 180.0 / M_PI},
                    {"edges", s.joint->edges},
                    {"outliers", s.joint->outliers}};
    }
    if (s.baseline) {
      baseline_errors.push_back(s.baseline_position_error);
      baseline_heading.push_back(s.baseline_heading_error * 180.0 / M_PI);
    }
    if (s.state == RegistrationState::kLocked) {
      ++locked;
      locked_errors.push_back(s.position_error);
      locked_heading.push_back(s.heading_error * 180.0 / M_PI);
      wrong += wrong_lock(s.position_error, s.heading_error);
      good += good_lock(s.position_error, s.heading_error);
      if (s.joint) {
        joint_errors.push_back(s.joint_position_error);
        joint_heading.push_back(s.joint_heading_error * 180.0 / M_PI);
        joint_wrong += wrong_lock(s.joint_position_error, s.joint_heading_error);
        joint_good += good_lock(s.joint_position_error, s.joint_heading_error);
      }
    }
    sensors.push_back(std::move(j));
  }
  const nlohmann::json robot = robot_figures(result.trajectory, result.truth);
  nlohmann::json summary = {
      {"scenario", spec.name},
      {"sensors", sensors},
      {"locked", locked},
      {"total", result.sensors.size()},
      {"locked_wrong", wrong},
      {"locked_within_50mm_1deg", good},
      {"position_error_m", mean_max(locked_errors)},
      {"heading_error_deg", mean_max(locked_heading)},
      {"baseline_point_to_point_icp",
       {{"position_error_m", mean_max(baseline_errors)},
        {"heading_error_deg", mean_max(baseline_heading)}}},
      {"robot", robot},
      {"timings",
       {{"simulated_s", result.simulated_s},
        {"wall_s", result.wall_s},
        {"slam_s", result.slam_s},
        {"sensors_s", result.sensors_s},
        {"fusion_s", result.fusion_s},
        {"registration_ms", stats(result.registration_ms)},
        {"search_ms", stats(result.search_ms)},
        {"icp_ms", stats(result.icp_ms)}}},
      {"counts", {{"sensor_scans", result.sensor_scans}, {"motion_events", result.motion_events}}}};
  if (result.joint) {
    const JointOutcome& jo = *result.joint;
    summary["joint"] = {{"sensors", joint_errors.size()},
                        {"locked_wrong", joint_wrong},
                        {"locked_within_50mm_1deg", joint_good},
                        {"position_error_m", mean_max(joint_errors)},
                        {"heading_error_deg", mean_max(joint_heading)},
                        {"robot", robot_figures(jo.trajectory, result.truth)},
                        {"submaps", jo.submaps},
                        {"sensor_edges", jo.sensor_edges},
                        {"matches_tried", jo.matches_tried},
                        {"match_s", jo.match_s},
                        {"solve_s", jo.solve_s},
                        {"solver_iterations", jo.solver_iterations}};
  }
  if (result.interrupted) summary["interrupted"] = true;
  io::write_file(dir / "summary.json", summary.dump(2) + "\n");
}

}  // namespace sensornet::scenario

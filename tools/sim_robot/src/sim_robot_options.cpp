#include "sensornet/sim_robot/sim_robot_options.hpp"

#include <cmath>

#include "sensornet/config/checks.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/config/dds_section.hpp"

namespace sensornet::sim_robot {
namespace {

using config::Check;
using config::ConfigNode;
using config::not_empty;
using config::one_of;
using config::resolve;
using robot_sim::ScanTiming;
using robot_sim::UnorderedStamps;

const Check<double> positive = config::positive;
const Check<double> non_negative = config::non_negative;

}  // namespace

SimRobotNodeOptions parse_sim_robot_options(const std::string& yaml, const std::string& source_name,
                                            const std::filesystem::path& base_dir) {
  const ConfigNode root = ConfigNode::load_string(yaml, source_name);
  SimRobotNodeOptions o;
  o.robot_id = root.get("robot_id", o.robot_id, Check<std::string>(not_empty));
  o.log_level = root.get("log_level", o.log_level, config::log_level());

  const ConfigNode world = root["world"];
  if (world.has("yaml")) {
    (void)world.get("yaml", std::string());
    throw world.error("yaml",
                      "not supported yet (map files need the tools library); use world.carmen");
  }
  const auto carmen = world.get("carmen", std::string());
  if (carmen.empty()) throw world.error("carmen", "is required (a corrected CARMEN log)");
  o.world_carmen = resolve(carmen, base_dir);
  o.world_resolution = world.get("resolution", o.world_resolution, config::in_range(0.01, 1.0));

  const ConfigNode path = root["path"];
  const bool has_trajectory = path.has("trajectory");
  const bool has_waypoints = path.has("waypoints");
  if (has_trajectory == has_waypoints) {
    throw path.error("trajectory", "give exactly one of path.trajectory or path.waypoints");
  }
  const auto trajectory = path.get("trajectory", std::string(), Check<std::string>(not_empty));
  if (has_trajectory) {
    o.trajectory_log = trajectory == "carmen" ? o.world_carmen : resolve(trajectory, base_dir);
  }
  const auto waypoints = path.get("waypoints", std::vector<std::vector<double>>{});
  for (const auto& p : waypoints) {
    if (p.size() != 2 || !std::isfinite(p[0]) || !std::isfinite(p[1])) {
      throw path.error("waypoints", "each point must be [x, y] (two finite numbers)");
    }
    o.waypoints.push_back({p[0], p[1]});
  }
  if (has_waypoints && o.waypoints.size() < 2) {
    throw path.error("waypoints", "needs at least two points");
  }
  o.speed = path.get("speed", o.speed, positive);
  o.max_angular_rate = path.get("max_angular_rate", o.max_angular_rate, positive);
  if (path.has("initial_heading")) {
    o.initial_heading = path.get("initial_heading", 0.0, Check<double>(config::finite));
  } else {
    (void)path.get("initial_heading", 0.0);
  }
  const auto timing =
      path.get("scan_timing", std::string("periodic"), one_of({"periodic", "trajectory"}));
  o.scan_timing = timing == "trajectory" ? ScanTiming::kTrajectoryStamps : ScanTiming::kPeriodic;
  if (o.scan_timing == ScanTiming::kTrajectoryStamps && !has_trajectory) {
    throw path.error("scan_timing", "'trajectory' needs path.trajectory");
  }
  const auto unordered =
      path.get("unordered", std::string("skip"), one_of({"skip", "error", "index"}));
  o.trajectory.unordered = unordered == "error"   ? UnorderedStamps::kError
                           : unordered == "index" ? UnorderedStamps::kByIndex
                                                  : UnorderedStamps::kSkip;
  o.trajectory.index_period = path.get("index_period", o.trajectory.index_period, positive);

  const ConfigNode lidar = root["lidar"];
  o.lidar_model = lidar.get("model", o.lidar_model, one_of({"utm30lx", "urg04lx"}));
  o.sensor_id = lidar.get("sensor_id", o.sensor_id);
  o.mounting = config::read_pose(lidar, "mounting", o.mounting);
  o.scan_every = lidar.get("scan_every", o.scan_every);
  o.distortion = lidar.get("distortion", o.distortion);
  o.lidar_noise = lidar.get("noise", o.lidar_noise);

  const ConfigNode odom = root["odometry"];
  o.odom_rate_hz = odom.get("rate_hz", o.odom_rate_hz, config::in_range(0.0, 10000.0));
  const ConfigNode noise = odom["noise"];
  o.noise.alpha1 = noise.get("alpha1", o.noise.alpha1, non_negative);
  o.noise.alpha2 = noise.get("alpha2", o.noise.alpha2, non_negative);
  o.noise.alpha3 = noise.get("alpha3", o.noise.alpha3, non_negative);
  o.noise.alpha4 = noise.get("alpha4", o.noise.alpha4, non_negative);
  o.noise.scale_error =
      noise.get("scale_error", o.noise.scale_error, Check<double>([](const double& v) {
                  return v > -1.0 && std::isfinite(v) ? "" : "must be > -1";
                }));
  o.noise.heading_drift =
      noise.get("heading_drift", o.noise.heading_drift, Check<double>(config::finite));
  if (o.odom_rate_hz == 0.0 && o.scan_every == 0) {
    throw odom.error("rate_hz", "0 (one odometry per scan) needs scans (lidar.scan_every > 0)");
  }

  o.seed = root.get("seed", o.seed);
  o.realtime = root.get("realtime", o.realtime);
  o.realtime_factor = root.get("realtime_factor", o.realtime_factor, positive);
  o.wall_stamps = root.get("stamps", std::string("wall"), one_of({"wall", "path"})) == "wall";
  o.wait_for_reader = root.get("wait_for_reader", o.wait_for_reader, non_negative);
  o.wait_for_readers = root.get(
      "wait_for_readers", o.wait_for_readers,
      Check<int32_t>([](const int32_t& v) { return std::string(v >= 1 ? "" : "must be >= 1"); }));
  o.status_rate_hz = root.get("status_rate_hz", o.status_rate_hz, positive);
  o.progress_interval = root.get("progress_interval", o.progress_interval, non_negative);

  o.dds = config::read_dds_section(root, o.dds);

  root.reject_unknown();
  return o;
}

SimRobotNodeOptions load_sim_robot_options(const std::filesystem::path& file) {
  return parse_sim_robot_options(config::read_config_text(file), file.string(), file.parent_path());
}

}  // namespace sensornet::sim_robot

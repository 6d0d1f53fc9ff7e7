#include "sensornet/robot_node/robot_node_options.hpp"

#include "sensornet/config/checks.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/config/dds_section.hpp"

namespace sensornet::robot_node {
namespace {

using config::Check;
using config::ConfigNode;

Check<double> positive = config::positive;
Check<double> non_negative = config::non_negative;

using config::int_range;

void read_slam(const ConfigNode& n, slam::FastSlamOptions& o) {
  o.particles = n.get("particles", o.particles, int_range(1, 10000));
  o.seed = n.get("seed", o.seed);
  o.threads = n.get("threads", o.threads);
  o.linear_update = n.get("linear_update", o.linear_update, positive);
  o.angular_update = n.get("angular_update", o.angular_update, positive);
  o.resample_threshold = n.get("resample_threshold", o.resample_threshold, config::in_range(0, 1));
  o.min_match_score = n.get("min_match_score", o.min_match_score, config::in_range(0, 1));
  o.proposal_linear = n.get("proposal_linear", o.proposal_linear, positive);
  o.proposal_angular = n.get("proposal_angular", o.proposal_angular, positive);
  o.match_from_sample = n.get("match_from_sample", o.match_from_sample);
  o.track_scans = n.get("track_scans", o.track_scans);
  o.use_sensor_maps = n.get("use_sensor_maps", o.use_sensor_maps);
  o.sensor_evidence_weight =
      n.get("sensor_evidence_weight", o.sensor_evidence_weight, non_negative);
  const ConfigNode map = n["map"];
  o.map.resolution = map.get("resolution", o.map.resolution, config::in_range(0.01, 1.0));
  o.map.p_hit = map.get("p_hit", o.map.p_hit, config::in_range(0.5, 1.0));
  o.map.p_miss = map.get("p_miss", o.map.p_miss, config::in_range(0.0, 0.5));
  o.map.p_min = map.get("p_min", o.map.p_min, config::in_range(0.0, 0.5));
  o.map.p_max = map.get("p_max", o.map.p_max, config::in_range(0.5, 1.0));
  o.map.p_occupied = map.get("p_occupied", o.map.p_occupied, config::in_range(0.5, 1.0));
  o.map.field_sigma = map.get("field_sigma", o.map.field_sigma, positive);
  o.map.field_radius = map.get("field_radius", o.map.field_radius, int_range(1, 10));
  const ConfigNode m = n["matcher"];
  o.matcher.angular_search = m.get("angular_search", o.matcher.angular_search, non_negative);
  o.matcher.angular_search_step =
      m.get("angular_search_step", o.matcher.angular_search_step, positive);
  o.matcher.linear_step = m.get("linear_step", o.matcher.linear_step, positive);
  o.matcher.angular_step = m.get("angular_step", o.matcher.angular_step, positive);
  o.matcher.refinements = m.get("refinements", o.matcher.refinements, int_range(0, 20));
  o.matcher.max_evaluations =
      m.get("max_evaluations", o.matcher.max_evaluations, int_range(1, 100000));
  o.matcher.z_random = m.get("z_random", o.matcher.z_random, config::in_range(0.001, 0.999));
  o.matcher.temperature = m.get("temperature", o.matcher.temperature, positive);
  o.matcher.heading_prior_dof =
      m.get("heading_prior_dof", o.matcher.heading_prior_dof, config::in_range(0.0, 1e6));
  const ConfigNode mo = n["motion"];
  o.motion.alpha1 = mo.get("alpha1", o.motion.alpha1, non_negative);
  o.motion.alpha2 = mo.get("alpha2", o.motion.alpha2, non_negative);
  o.motion.alpha3 = mo.get("alpha3", o.motion.alpha3, non_negative);
  o.motion.alpha4 = mo.get("alpha4", o.motion.alpha4, non_negative);
  const ConfigNode s = n["scan"];
  o.scan.range_cutoff = s.get("range_cutoff", o.scan.range_cutoff, positive);
  o.scan.range_min = s.get("range_min", o.scan.range_min, non_negative);
  o.scan.match_decimation = s.get("match_decimation", o.scan.match_decimation, int_range(1, 100));
  o.scan.correct_motion = s.get("correct_motion", o.scan.correct_motion);
  o.scan.mounting = config::read_pose(s, "mounting", o.scan.mounting);
}

void read_backend(const ConfigNode& n, BackendSection& section) {
  section.enabled = n.get("enabled", section.enabled);
  const std::string input = n.get<std::string>(
      "input", section.input == BackendInput::kOdometry ? "odometry" : "front_end",
      [](const std::string& v) {
        return v == "odometry" || v == "front_end" ? "" : "must be odometry or front_end";
      });
  section.input = input == "odometry" ? BackendInput::kOdometry : BackendInput::kFrontEnd;
  section.run_front_end = n.get("run_front_end", section.run_front_end);
  backend::BackendOptions& o = section.options;
  o.resolution = n.get("resolution", o.resolution, config::in_range(0.01, 1.0));
  o.max_range = n.get("max_range", o.max_range, positive);
  o.submap_travel = n.get("submap_travel", o.submap_travel, positive);
  o.node_travel = n.get("node_travel", o.node_travel, non_negative);
  o.rotation_travel_radius =
      n.get("rotation_travel_radius", o.rotation_travel_radius, non_negative);
  o.local_matching = n.get("local_matching", o.local_matching);
  o.local_max_correction = n.get("local_max_correction", o.local_max_correction, positive);
  o.local_max_rotation = n.get("local_max_rotation", o.local_max_rotation, positive);
  o.local_min_inlier_fraction =
      n.get("local_min_inlier_fraction", o.local_min_inlier_fraction, config::in_range(0, 1));
  o.local_max_rms = n.get("local_max_rms", o.local_max_rms, positive);
  o.local_motion_prior = n.get("local_motion_prior", o.local_motion_prior);
  o.local_search = n.get("local_search", o.local_search);
  o.local_heading_slip =
      n.get("local_heading_slip", o.local_heading_slip, config::in_range(0, 100));
  o.points_per_independent = n.get("points_per_independent", o.points_per_independent, positive);
  o.min_translation_sigma = n.get("min_translation_sigma", o.min_translation_sigma, positive);
  o.min_rotation_sigma = n.get("min_rotation_sigma", o.min_rotation_sigma, positive);
  o.motion_edges = n.get("motion_edges", o.motion_edges);
  o.motion_min_sigma = n.get("motion_min_sigma", o.motion_min_sigma, positive);
  o.motion_sigma_per_metre =
      n.get("motion_sigma_per_metre", o.motion_sigma_per_metre, non_negative);
  o.motion_sigma_per_radian =
      n.get("motion_sigma_per_radian", o.motion_sigma_per_radian, non_negative);
  o.closure_search_travel = n.get("closure_search_travel", o.closure_search_travel, positive);
  o.window_xy_base = n.get("window_xy_base", o.window_xy_base, non_negative);
  o.window_xy_per_metre = n.get("window_xy_per_metre", o.window_xy_per_metre, non_negative);
  o.window_xy_max = n.get("window_xy_max", o.window_xy_max, positive);
  o.window_theta_base = n.get("window_theta_base", o.window_theta_base, non_negative);
  o.window_theta_per_metre =
      n.get("window_theta_per_metre", o.window_theta_per_metre, non_negative);
  o.window_theta_max = n.get("window_theta_max", o.window_theta_max, positive);
  o.closure_reach = n.get("closure_reach", o.closure_reach, non_negative);
  o.closure_exclude_recent_submaps =
      n.get("closure_exclude_recent_submaps", o.closure_exclude_recent_submaps);
  o.closure_max_submaps_per_scan =
      n.get("closure_max_submaps_per_scan", o.closure_max_submaps_per_scan);
  o.closure_min_score = n.get("closure_min_score", o.closure_min_score, config::in_range(0, 1));
  o.closure_max_second_ratio =
      n.get("closure_max_second_ratio", o.closure_max_second_ratio, config::in_range(0, 1));
  o.closure_loss_scale = n.get("closure_loss_scale", o.closure_loss_scale, positive);
  o.closure_sigma_factor = n.get("closure_sigma_factor", o.closure_sigma_factor, positive);
  o.gnc_scale_factors = n.get("gnc_scale_factors", o.gnc_scale_factors);
  o.outlier_strikes = n.get("outlier_strikes", o.outlier_strikes, int_range(0, 1000));
  o.optimize_every_closures = n.get("optimize_every_closures", o.optimize_every_closures);
  o.optimize_every_travel = n.get("optimize_every_travel", o.optimize_every_travel, non_negative);
  o.optimize_latency_scans = n.get("optimize_latency_scans", o.optimize_latency_scans);
  o.background = n.get("background", o.background);
  o.optimizer_iterations =
      n.get("optimizer_iterations", o.optimizer_iterations, int_range(1, 10000));
  o.final_optimizer_iterations =
      n.get("final_optimizer_iterations", o.final_optimizer_iterations, int_range(1, 10000));
  o.final_outlier_rounds = n.get("final_outlier_rounds", o.final_outlier_rounds, int_range(0, 100));
  o.search_min_score = n.get("search_min_score", o.search_min_score, config::in_range(0, 1));
  o.search_partitions = n.get("search_partitions", o.search_partitions, int_range(1, 64));
  o.search_threads = n.get("search_threads", o.search_threads, int_range(1, 64));
  o.search_cache_mb = n.get("search_cache_mb", o.search_cache_mb, config::in_range(0.0, 1e6));
}

}  // namespace

RobotNodeOptions parse_robot_node_options(const std::string& yaml, const std::string& source_name) {
  const ConfigNode root = ConfigNode::load_string(yaml, source_name);
  RobotNodeOptions o;
  o.log_level = root.get("log_level", o.log_level);
  read_slam(root["slam"], o.slam);
  read_backend(root["backend"], o.backend);
  const ConfigNode live = root["live"];
  o.live.robot_id = live.get("robot_id", o.live.robot_id);
  o.live.dds = config::read_dds_section(root, o.live.dds);
  o.input = validation::read_input_section(root, o.input);
  o.live.map_rate_hz = live.get("map_rate_hz", o.live.map_rate_hz, config::in_range(0.01, 1.0));
  o.live.pose_rate_hz = live.get("pose_rate_hz", o.live.pose_rate_hz, positive);
  o.live.trajectory_rate_hz = live.get("trajectory_rate_hz", o.live.trajectory_rate_hz, positive);
  o.live.status_rate_hz = live.get("status_rate_hz", o.live.status_rate_hz, positive);
  o.publish.graph_period =
      root["publish"].get("graph_period", o.publish.graph_period, config::in_range(0.0, 3600.0));
  root.reject_unknown();
  try {
    o.slam.validate();
    o.backend.options.validate();
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(source_name + ": " + e.what());
  }
  return o;
}

RobotNodeOptions load_robot_node_options(const std::filesystem::path& file) {
  return parse_robot_node_options(config::read_config_text(file), file.string());
}

}  // namespace sensornet::robot_node

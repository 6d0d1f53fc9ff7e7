#include "sensornet/fusion_server/fusion_server_options.hpp"

#include "sensornet/config/checks.hpp"
#include "sensornet/config/config_node.hpp"

namespace sensornet::fusion_server {
namespace {

using config::Check;
using config::ConfigNode;

const Check<double> positive = config::positive;
const Check<double> non_negative = config::non_negative;
const Check<double> unit = config::in_range(0.0, 1.0);

using config::int_range;

void read_registration(const ConfigNode& n, fusion::RegistrationOptions& o) {
  o.guess_window_xy = n.get("guess_window_xy", o.guess_window_xy, positive);
  o.guess_window_theta = n.get("guess_window_theta", o.guess_window_theta, positive);
  o.target_margin = n.get("target_margin", o.target_margin, non_negative);
  const ConfigNode s = n["search"];
  o.search.coarse_factor = s.get("coarse_factor", o.search.coarse_factor, int_range(1, 16));
  o.search.min_score = s.get("min_score", o.search.min_score, unit);
  o.search.pyramid_depth = s.get("pyramid_depth", o.search.pyramid_depth, int_range(1, 10));
  o.search.candidates = s.get("candidates", o.search.candidates, int_range(1, 50));
  o.search.second_min_distance =
      s.get("second_min_distance", o.search.second_min_distance, positive);
  o.search.second_min_angle = s.get("second_min_angle", o.search.second_min_angle, positive);
  o.search.occupied_threshold =
      s.get("occupied_threshold", o.search.occupied_threshold, int_range(1, 100));
  const ConfigNode i = n["icp"];
  const std::string backend = i.get("backend", std::string(fusion::to_string(o.icp_backend)));
  if (backend == "ours") {
    o.icp_backend = fusion::IcpBackend::kOurs;
  } else if (backend == "pcl_icp") {
    o.icp_backend = fusion::IcpBackend::kPclIcp;
  } else if (backend == "pcl_gicp") {
    o.icp_backend = fusion::IcpBackend::kPclGicp;
  } else {
    throw i.error("backend", "'" + backend + "' is not one of ours, pcl_icp, pcl_gicp");
  }
  if (!fusion::icp_backend_available(o.icp_backend))
    throw i.error("backend", "'" + backend + "' needs a build with PCL (libpcl-dev)");
  o.icp.max_iterations = i.get("max_iterations", o.icp.max_iterations, int_range(1, 10000));
  o.icp.max_correspondence_distance =
      i.get("max_correspondence_distance", o.icp.max_correspondence_distance, positive);
  o.icp.min_correspondence_distance =
      i.get("min_correspondence_distance", o.icp.min_correspondence_distance, positive);
  o.icp.kernel_scale = i.get("kernel_scale", o.icp.kernel_scale, positive);
  o.icp.trim_fraction = i.get("trim_fraction", o.icp.trim_fraction, config::in_range(0.1, 1.0));
  const ConfigNode g = n["gate"];
  o.gate.min_points = static_cast<std::size_t>(
      g.get("min_points", static_cast<int>(o.gate.min_points), int_range(3, 1000000)));
  o.gate.min_search_score = g.get("min_search_score", o.gate.min_search_score, unit);
  o.gate.max_ambiguity = g.get("max_ambiguity", o.gate.max_ambiguity, config::in_range(0.01, 1.0));
  o.gate.max_refinement_shift =
      g.get("max_refinement_shift", o.gate.max_refinement_shift, positive);
  o.gate.max_refinement_turn = g.get("max_refinement_turn", o.gate.max_refinement_turn, positive);
  o.gate.min_overlap = g.get("min_overlap", o.gate.min_overlap, unit);
  o.gate.overlap_distance = g.get("overlap_distance", o.gate.overlap_distance, positive);
  o.gate.max_unmapped = g.get("max_unmapped", o.gate.max_unmapped, unit);
  o.gate.max_contradiction = g.get("max_contradiction", o.gate.max_contradiction, unit);
  o.gate.max_rms = g.get("max_rms", o.gate.max_rms, positive);
  o.gate.min_degeneracy = g.get("min_degeneracy", o.gate.min_degeneracy, unit);
  o.gate.max_slide = g.get("max_slide", o.gate.max_slide, positive);
  o.gate.max_position_sigma = g.get("max_position_sigma", o.gate.max_position_sigma, positive);
  o.gate.max_heading_sigma = g.get("max_heading_sigma", o.gate.max_heading_sigma, positive);
}

void read_fusion(const ConfigNode& n, fusion::FusionOptions& o) {
  read_registration(n["registration"], o.registration);
  o.lock_votes = n["lock"].get("votes", o.lock_votes, int_range(1, 100));
  const ConfigNode t = n["triggers"];
  o.retry_period = t.get("retry_period", o.retry_period, positive);
  o.motion_holdoff = t.get("motion_holdoff", o.motion_holdoff, non_negative);
  o.min_map_growth = t.get("min_map_growth", o.min_map_growth, positive);
  o.min_guess_coverage =
      t.get("min_guess_coverage", o.min_guess_coverage, config::in_range(0.01, 1.0));
  o.refine_period = t.get("refine_period", o.refine_period, non_negative);
  o.refine_window_xy = t.get("refine_window_xy", o.refine_window_xy, positive);
  o.refine_window_theta = t.get("refine_window_theta", o.refine_window_theta, positive);
  const ConfigNode d = n["displacement"];
  o.fit_check_period = d.get("fit_check_period", o.fit_check_period, non_negative);
  o.displaced_fit = d.get("displaced_fit", o.displaced_fit, config::in_range(0.01, 0.99));
  o.displaced_checks = d.get("displaced_checks", o.displaced_checks, int_range(1, 10000));
  o.fit_min_judged = static_cast<std::size_t>(
      d.get("fit_min_judged", static_cast<int>(o.fit_min_judged), int_range(1, 100000)));
  o.rebuild_min_scans = d.get("rebuild_min_scans", o.rebuild_min_scans, int_range(1, 100000));
  o.fit.wall_distance = d.get("wall_distance", o.fit.wall_distance, positive);
  o.fit.range_cutoff = d.get("range_cutoff", o.fit.range_cutoff, positive);
  const ConfigNode c = n["contradiction"];
  o.contradicting_maps = c.get("robot_maps", o.contradicting_maps, int_range(1, 10000));
  o.local_map_change = c.get("map_change", o.local_map_change, config::in_range(0.01, 0.99));
  const ConfigNode j = n["join"];
  o.join.robot_weight = j.get("robot_weight", o.join.robot_weight, non_negative);
  o.join.clamp_min_probability =
      j.get("clamp_min_probability", o.join.clamp_min_probability, config::in_range(0.001, 0.499));
  o.join.clamp_max_probability =
      j.get("clamp_max_probability", o.join.clamp_max_probability, config::in_range(0.501, 0.999));
}

}  // namespace

FusionServerOptions parse_fusion_server_options(const std::string& yaml,
                                                const std::string& source_name) {
  const ConfigNode root = ConfigNode::load_string(yaml, source_name);
  FusionServerOptions o;
  o.log_level = root.get("log_level", o.log_level);
  read_fusion(root["fusion"], o.fusion);
  const ConfigNode jn = root["fusion"]["joining"];
  o.joining.enabled = jn.get("enabled", o.joining.enabled);
  o.joining.min_period = jn.get("min_period", o.joining.min_period, config::in_range(0.0, 3600.0));
  o.joining.submap_weight =
      jn.get("submap_weight", o.joining.submap_weight, config::in_range(0.01, 1.0));
  o.joining.graph.min_known =
      jn.get("min_known", o.joining.graph.min_known, config::in_range(0.01, 1.0));
  o.joining.graph.min_inliers = static_cast<std::size_t>(
      jn.get("min_inliers", static_cast<int>(o.joining.graph.min_inliers), int_range(3, 100000)));
  o.joining.graph.min_edges = static_cast<std::size_t>(
      jn.get("min_edges", static_cast<int>(o.joining.graph.min_edges), int_range(1, 1000)));
  o.joining.graph.max_rms = jn.get("max_rms", o.joining.graph.max_rms, positive);
  const ConfigNode s = root["server"];
  o.server.robot_id = s.get("robot_id", o.server.robot_id);
  o.server.state_dir = s.get("state_dir", o.server.state_dir.string());
  o.server.output_dir = s.get("output_dir", o.server.output_dir.string());
  o.server.step_rate_hz = s.get("step_rate_hz", o.server.step_rate_hz, positive);
  // The step's pool is the server's to size, though FusionCore runs it (fusion.threads).
  o.fusion.threads = static_cast<unsigned>(
      s.get("registration_threads", static_cast<int>(o.fusion.threads), int_range(0, 256)));
  o.server.global_map_rate_hz =
      s.get("global_map_rate_hz", o.server.global_map_rate_hz, config::in_range(0.01, 1.0));
  o.server.status_rate_hz = s.get("status_rate_hz", o.server.status_rate_hz, positive);
  o.server.save_period_s = s.get("save_period_s", o.server.save_period_s, positive);
  o.server.publisher_timeout_s =
      s.get("publisher_timeout_s", o.server.publisher_timeout_s, positive);
  // guesses: [{id: s0, pose: [x, y, theta]}, ...]
  const ConfigNode guesses = s["guesses"];
  if (s.has("guesses") && !guesses.is_sequence()) throw s.error("guesses", "expected a list");
  for (std::size_t k = 0; s.has("guesses") && k < guesses.size(); ++k) {
    const ConfigNode g = guesses.at(k);
    const std::string id = g.require<std::string>("id");
    if (o.server.guesses.count(id) != 0) throw g.error("id", "'" + id + "' given twice");
    o.server.guesses[id] = config::require_pose(g, "pose");
  }
  o.server.dds = config::read_dds_section(root, o.server.dds);
  o.input = validation::read_input_section(root, o.input);
  root.reject_unknown();
  try {
    o.fusion.validate();
    o.joining.validate();
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(source_name + ": " + e.what());
  }
  return o;
}

FusionServerOptions load_fusion_server_options(const std::filesystem::path& file) {
  return parse_fusion_server_options(config::read_config_text(file), file.string());
}

}  // namespace sensornet::fusion_server

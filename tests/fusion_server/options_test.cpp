// fusion_server configuration: the shipped file documents exactly the defaults, and bad
// input is an error naming the file and the key.

#include <gtest/gtest.h>

#include "sensornet/config/config_node.hpp"
#include "sensornet/fusion_server/fusion_server_options.hpp"

namespace sensornet::fusion_server {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    (void)parse_fusion_server_options(yaml, "test.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FusionServerOptions, ShippedConfigIsTheDefaults) {
  const FusionServerOptions o = load_fusion_server_options(SENSORNET_CONFIG_DIR "/fusion.yaml");
  const FusionServerOptions d;
  EXPECT_EQ(o.log_level, d.log_level);
  // fusion.registration
  const auto& r = o.fusion.registration;
  const auto& dr = d.fusion.registration;
  EXPECT_DOUBLE_EQ(r.guess_window_xy, dr.guess_window_xy);
  EXPECT_DOUBLE_EQ(r.guess_window_theta, dr.guess_window_theta);
  EXPECT_DOUBLE_EQ(r.target_margin, dr.target_margin);
  // fusion.registration.search
  EXPECT_EQ(r.search.coarse_factor, dr.search.coarse_factor);
  EXPECT_DOUBLE_EQ(r.search.min_score, dr.search.min_score);
  EXPECT_EQ(r.search.pyramid_depth, dr.search.pyramid_depth);
  EXPECT_EQ(r.search.candidates, dr.search.candidates);
  EXPECT_DOUBLE_EQ(r.search.second_min_distance, dr.search.second_min_distance);
  EXPECT_DOUBLE_EQ(r.search.second_min_angle, dr.search.second_min_angle);
  EXPECT_EQ(r.search.occupied_threshold, dr.search.occupied_threshold);
  // fusion.registration.icp
  EXPECT_EQ(r.icp.max_iterations, dr.icp.max_iterations);
  EXPECT_DOUBLE_EQ(r.icp.max_correspondence_distance, dr.icp.max_correspondence_distance);
  EXPECT_DOUBLE_EQ(r.icp.min_correspondence_distance, dr.icp.min_correspondence_distance);
  EXPECT_DOUBLE_EQ(r.icp.kernel_scale, dr.icp.kernel_scale);
  EXPECT_DOUBLE_EQ(r.icp.trim_fraction, dr.icp.trim_fraction);
  // fusion.registration.gate
  EXPECT_EQ(r.gate.min_points, dr.gate.min_points);
  EXPECT_DOUBLE_EQ(r.gate.min_search_score, dr.gate.min_search_score);
  EXPECT_DOUBLE_EQ(r.gate.max_ambiguity, dr.gate.max_ambiguity);
  EXPECT_DOUBLE_EQ(r.gate.max_refinement_shift, dr.gate.max_refinement_shift);
  EXPECT_DOUBLE_EQ(r.gate.max_refinement_turn, dr.gate.max_refinement_turn);
  EXPECT_DOUBLE_EQ(r.gate.min_overlap, dr.gate.min_overlap);
  EXPECT_DOUBLE_EQ(r.gate.overlap_distance, dr.gate.overlap_distance);
  EXPECT_DOUBLE_EQ(r.gate.max_rms, dr.gate.max_rms);
  EXPECT_DOUBLE_EQ(r.gate.min_degeneracy, dr.gate.min_degeneracy);
  EXPECT_DOUBLE_EQ(r.gate.max_position_sigma, dr.gate.max_position_sigma);
  EXPECT_DOUBLE_EQ(r.gate.max_heading_sigma, dr.gate.max_heading_sigma);
  // fusion.triggers
  EXPECT_EQ(o.fusion.contradicting_maps, d.fusion.contradicting_maps);
  EXPECT_DOUBLE_EQ(o.fusion.local_map_change, d.fusion.local_map_change);
  EXPECT_DOUBLE_EQ(o.input.max_speed, d.input.max_speed);
  EXPECT_DOUBLE_EQ(o.input.world_extent, d.input.world_extent);
  EXPECT_EQ(o.input.max_map_cells, d.input.max_map_cells);
  EXPECT_DOUBLE_EQ(o.fusion.retry_period, d.fusion.retry_period);
  EXPECT_DOUBLE_EQ(o.fusion.motion_holdoff, d.fusion.motion_holdoff);
  EXPECT_DOUBLE_EQ(o.fusion.min_map_growth, d.fusion.min_map_growth);
  EXPECT_DOUBLE_EQ(o.fusion.min_guess_coverage, d.fusion.min_guess_coverage);
  EXPECT_DOUBLE_EQ(o.fusion.refine_period, d.fusion.refine_period);
  EXPECT_DOUBLE_EQ(o.fusion.refine_window_xy, d.fusion.refine_window_xy);
  EXPECT_DOUBLE_EQ(o.fusion.refine_window_theta, d.fusion.refine_window_theta);
  // fusion.displacement
  EXPECT_DOUBLE_EQ(o.fusion.fit_check_period, d.fusion.fit_check_period);
  EXPECT_DOUBLE_EQ(o.fusion.displaced_fit, d.fusion.displaced_fit);
  EXPECT_EQ(o.fusion.displaced_checks, d.fusion.displaced_checks);
  EXPECT_EQ(o.fusion.fit_min_judged, d.fusion.fit_min_judged);
  EXPECT_EQ(o.fusion.rebuild_min_scans, d.fusion.rebuild_min_scans);
  EXPECT_DOUBLE_EQ(o.fusion.fit.wall_distance, d.fusion.fit.wall_distance);
  EXPECT_DOUBLE_EQ(o.fusion.fit.range_cutoff, d.fusion.fit.range_cutoff);
  // fusion.join
  EXPECT_DOUBLE_EQ(o.fusion.join.robot_weight, d.fusion.join.robot_weight);
  EXPECT_DOUBLE_EQ(o.fusion.join.clamp_min_probability, d.fusion.join.clamp_min_probability);
  EXPECT_DOUBLE_EQ(o.fusion.join.clamp_max_probability, d.fusion.join.clamp_max_probability);
  // server
  EXPECT_EQ(o.server.robot_id, d.server.robot_id);
  EXPECT_EQ(o.server.state_dir, d.server.state_dir);
  EXPECT_EQ(o.server.output_dir, d.server.output_dir);
  EXPECT_DOUBLE_EQ(o.server.step_rate_hz, d.server.step_rate_hz);
  EXPECT_EQ(o.fusion.threads, d.fusion.threads);
  EXPECT_DOUBLE_EQ(o.server.global_map_rate_hz, d.server.global_map_rate_hz);
  EXPECT_DOUBLE_EQ(o.server.status_rate_hz, d.server.status_rate_hz);
  EXPECT_DOUBLE_EQ(o.server.save_period_s, d.server.save_period_s);
  EXPECT_TRUE(o.server.guesses.empty());
  // dds
  EXPECT_EQ(o.server.dds.vendor, d.server.dds.vendor);
  EXPECT_EQ(o.server.dds.domain, d.server.dds.domain);
  EXPECT_EQ(o.server.dds.loopback, d.server.dds.loopback);
  EXPECT_EQ(o.server.dds.peers, d.server.dds.peers);
}

TEST(FusionServerOptions, AnEmptyFileIsTheDefaults) {
  const FusionServerOptions o = parse_fusion_server_options("", "empty.yaml");
  EXPECT_EQ(o.server.robot_id, "robot");
  EXPECT_DOUBLE_EQ(o.fusion.registration.gate.max_rms, 0.06);
  EXPECT_DOUBLE_EQ(o.fusion.retry_period, 10.0);
}

TEST(FusionServerOptions, ValuesAreRead) {
  const FusionServerOptions o = parse_fusion_server_options(
      "fusion:\n"
      "  registration: {gate: {max_rms: 0.08, min_points: 40}, search: {candidates: 5}}\n"
      "  triggers: {retry_period: 3.5}\n"
      "  displacement: {displaced_checks: 4, wall_distance: 0.2}\n"
      "  join: {robot_weight: 0.5}\n"
      "server: {robot_id: r2, step_rate_hz: 4, save_period_s: 2.5, registration_threads: 3}\n"
      "dds: {domain: 17, loopback: false}\n",
      "t.yaml");
  EXPECT_DOUBLE_EQ(o.fusion.registration.gate.max_rms, 0.08);
  EXPECT_EQ(o.fusion.registration.gate.min_points, 40U);
  EXPECT_EQ(o.fusion.registration.search.candidates, 5);
  EXPECT_DOUBLE_EQ(o.fusion.retry_period, 3.5);
  EXPECT_EQ(o.fusion.displaced_checks, 4);
  EXPECT_DOUBLE_EQ(o.fusion.fit.wall_distance, 0.2);
  EXPECT_DOUBLE_EQ(o.fusion.join.robot_weight, 0.5);
  EXPECT_EQ(o.server.robot_id, "r2");
  EXPECT_DOUBLE_EQ(o.server.step_rate_hz, 4.0);
  EXPECT_DOUBLE_EQ(o.server.save_period_s, 2.5);
  EXPECT_EQ(o.fusion.threads, 3U);
  EXPECT_EQ(o.server.dds.domain, 17U);
  EXPECT_FALSE(o.server.dds.loopback);
}

TEST(FusionServerOptions, AnUnknownKeyIsAnErrorNamingIt) {
  const std::string e = error_of("fusion:\n  registration:\n    gate: {colour: red}\n");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key fusion.registration.gate.colour"), std::string::npos) << e;
  // A whole section in the wrong place is named too.
  EXPECT_NE(error_of("fusion: {gate: {colour: red}}\n").find("fusion.gate"), std::string::npos);
  EXPECT_NE(error_of("server: {robotid: r}\n").find("server.robotid"), std::string::npos);
  EXPECT_NE(error_of("server: {guesses: [{id: s0, pose: [0, 0, 0], colour: red}]}\n")
                .find("server.guesses[0].colour"),
            std::string::npos);
}

TEST(FusionServerOptions, AnOutOfRangeValueNamesItsKey) {
  EXPECT_NE(error_of("fusion: {registration: {gate: {min_overlap: 1.5}}}\n")
                .find("fusion.registration.gate.min_overlap: must be in"),
            std::string::npos)
      << error_of("fusion: {registration: {gate: {min_overlap: 1.5}}}\n");
  EXPECT_NE(error_of("fusion: {registration: {search: {coarse_factor: 0}}}\n")
                .find("fusion.registration.search.coarse_factor: must be in [1, 16]"),
            std::string::npos);
  EXPECT_NE(
      error_of("fusion: {triggers: {retry_period: -1}}\n").find("fusion.triggers.retry_period"),
      std::string::npos);
  EXPECT_NE(error_of("fusion: {displacement: {displaced_fit: 1.0}}\n")
                .find("fusion.displacement.displaced_fit"),
            std::string::npos);
  EXPECT_NE(error_of("fusion: {join: {clamp_max_probability: 0.3}}\n")
                .find("fusion.join.clamp_max_probability"),
            std::string::npos);
  EXPECT_NE(error_of("server: {global_map_rate_hz: 2}\n").find("server.global_map_rate_hz"),
            std::string::npos)
      << "the global map is published at most at 1 Hz";
  EXPECT_NE(error_of("dds: {domain: 300}\n").find("dds.domain"), std::string::npos);
  EXPECT_NE(error_of("server: {step_rate_hz: fast}\n").find("server.step_rate_hz"),
            std::string::npos);
  EXPECT_NE(error_of("server: {registration_threads: -1}\n").find("server.registration_threads"),
            std::string::npos);
}

TEST(FusionServerOptions, GuessesAreParsed) {
  const FusionServerOptions o = parse_fusion_server_options(
      "server:\n  guesses:\n    - {id: s0, pose: [1.5, -2.0, 0.25]}\n    - {id: s1, pose: [0, 3, "
      "-1]}\n",
      "t.yaml");
  ASSERT_EQ(o.server.guesses.size(), 2U);
  EXPECT_EQ(o.server.guesses.at("s0"), (Pose2D{1.5, -2.0, 0.25}));
  EXPECT_EQ(o.server.guesses.at("s1"), (Pose2D{0.0, 3.0, -1.0}));
}

TEST(FusionServerOptions, BadGuessesNameTheKey) {
  const std::string twice =
      error_of("server: {guesses: [{id: s0, pose: [0, 0, 0]}, {id: s0, pose: [1, 1, 0]}]}\n");
  EXPECT_NE(twice.find("server.guesses[1].id: 's0' given twice"), std::string::npos) << twice;
  EXPECT_NE(error_of("server: {guesses: [{id: s0, pose: [0, 0]}]}\n")
                .find("server.guesses[0].pose: expected [x, y, theta]"),
            std::string::npos);
  EXPECT_NE(error_of("server: {guesses: [{pose: [0, 0, 0]}]}\n").find("server.guesses[0].id"),
            std::string::npos);
  EXPECT_NE(error_of("server: {guesses: {id: s0}}\n").find("server.guesses: expected a list"),
            std::string::npos);
}

}  // namespace
}  // namespace sensornet::fusion_server

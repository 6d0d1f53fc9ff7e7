// sensornet-eval: scores trajectories.
//   sensornet-eval traj EST REF [--json FILE] [--k 1,10,50] [--by-order] [--tolerance S]
// prints the pairing, ATE after the best rigid 2D alignment (RMSE/mean/median/max,
// heading RMSE) and RPE per k; optionally writes the same as JSON ("-" for stdout).
//   sensornet-eval relations TRAJ RELATIONS [--tolerance S] [--json FILE]
//                            [--max-trans M] [--max-rot DEG] [--min-used N] [--errors FILE]
//                            [--plot FILE.png]
// scores TRAJ against a relations file of the SLAM benchmark of Kümmerle et al. 2009
// (data/benchmark/*.relations): relations used and skipped, mean ± sample std of the
// absolute and squared translational and rotational errors, min, max; --errors writes every
// relation's errors with the poses taken for it; --plot draws where along the path they are.
// Exit 0 on success, 2 on bad input (the message names the file and line), 1 otherwise (an
// output that cannot be written among them; outputs are written whole or not at all).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensornet/app/logging.hpp"
#include "sensornet/eval/evaluate.hpp"
#include "sensornet/eval/relations.hpp"
#include "sensornet/eval/relations_plot.hpp"
#include "sensornet/eval/trajectory.hpp"
#include "sensornet/io/atomic_file.hpp"
#include "sensornet/version.hpp"

namespace {

constexpr int kBadInput = 2;

// Writes `j` to `json` ("-": stdout; "": nowhere).
void write_json(const nlohmann::json& j, const std::string& json) {
  if (json.empty()) return;
  const std::string text = j.dump(2) + "\n";
  if (json == "-") {
    std::fputs(text.c_str(), stdout);
    return;
  }
  sensornet::io::write_file(json, text);
  spdlog::info("wrote {}", json);
}

int run_traj(const std::string& est_file, const std::string& ref_file, const std::string& json,
             const sensornet::eval::EvalOptions& options) {
  using namespace sensornet::eval;
  const Trajectory est = read_trajectory(est_file);
  const Trajectory ref = read_trajectory(ref_file);
  const TrajEvaluation evaluation = evaluate(est, ref, options);
  if (!evaluation.association.notice.empty()) spdlog::warn("{}", evaluation.association.notice);
  std::fputs(format_report(evaluation).c_str(), stdout);
  write_json(to_json(evaluation), json);
  return 0;
}

// Regression guards for tests and CI: exit 1 when a figure is worse than stated.
struct RelationsBounds {
  double max_trans = 0.0;  // m, mean absolute translational error; 0: no bound
  double max_rot = 0.0;    // deg, mean absolute rotational error; 0: no bound
  std::size_t min_used = 0;
};

// One line per relation used, in file order: `t1 t2 trans_m rot_deg x1 y1 x2 y2` (the
// trajectory's poses taken for t1 and t2), so that `sort -k3 -g` lists the worst and a plot
// of column 3 over column 2 shows where along the path the error is.
void write_errors(const sensornet::eval::RelationsEvaluation& evaluation,
                  const sensornet::eval::Trajectory& trajectory,
                  const sensornet::eval::Relations& relations, const std::string& file) {
  sensornet::io::write_file(file, [&](std::ostream& out) {
    out << "# t1 t2 trans_m rot_deg x1 y1 x2 y2 (sensornet-eval relations)\n";
    for (const auto& e : evaluation.errors) {
      const auto& r = relations.relations[e.relation];
      const auto& a = trajectory.poses[e.pose1];
      const auto& b = trajectory.poses[e.pose2];
      out << fmt::format("{:.6f} {:.6f} {:.5f} {:.4f} {:.4f} {:.4f} {:.4f} {:.4f}\n", r.t1, r.t2,
                         e.trans, e.rot * 180.0 / M_PI, a.x, a.y, b.x, b.y);
    }
  });
}

int run_relations(const std::string& traj_file, const std::string& relations_file,
                  const std::string& json, const std::string& errors_file,
                  const std::string& plot_file, const sensornet::eval::RelationsOptions& options,
                  const RelationsBounds& bounds) {
  using namespace sensornet::eval;
  const Trajectory trajectory = read_trajectory(traj_file);
  const Relations relations = read_relations(relations_file);
  const RelationsEvaluation evaluation = evaluate_relations(trajectory, relations, options);
  if (!evaluation.notice.empty()) spdlog::warn("{}", evaluation.notice);
  std::fputs(format_report(evaluation).c_str(), stdout);
  write_json(to_json(evaluation), json);
  if (!errors_file.empty()) write_errors(evaluation, trajectory, relations, errors_file);
  if (!plot_file.empty()) write_relations_plot(trajectory, evaluation, plot_file);
  int rc = 0;
  if (bounds.max_trans > 0.0 && !(evaluation.trans.abs_mean <= bounds.max_trans)) {
    spdlog::error("mean translational error {:.4f} m is above the bound {:.4f} m",
                  evaluation.trans.abs_mean, bounds.max_trans);
    rc = 1;
  }
  if (bounds.max_rot > 0.0 && !(evaluation.rot.abs_mean <= bounds.max_rot)) {
    spdlog::error("mean rotational error {:.3f} deg is above the bound {:.3f} deg",
                  evaluation.rot.abs_mean, bounds.max_rot);
    rc = 1;
  }
  if (evaluation.errors.size() < bounds.min_used) {
    spdlog::error("{} relations used, fewer than the {} required", evaluation.errors.size(),
                  bounds.min_used);
    rc = 1;
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sensornet;
  CLI::App cli{
      "Score trajectories against a reference (ATE after rigid 2D alignment, RPE) or against "
      "the relations of the SLAM benchmark"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  cli.require_subcommand(1);
  std::string log_level = "info";
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");

  CLI::App* traj = cli.add_subcommand(
      "traj", "EST against REF; files of `timestamp x y theta` lines (# comments)");
  std::string est_file;
  std::string ref_file;
  std::string json;
  eval::EvalOptions options;
  traj->add_option("EST", est_file, "estimated trajectory")->required();
  traj->add_option("REF", ref_file, "reference trajectory")->required();
  traj->add_option("--json", json, "also write the results as JSON to FILE (- for stdout)");
  traj->add_option("--k", options.rpe_k, "RPE steps, comma-separated")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  traj->add_flag("--by-order", options.association.by_order,
                 "pair poses by scan order, not by timestamp");
  traj->add_option("--tolerance", options.association.tolerance, "s: timestamp association window")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();

  CLI::App* relations = cli.add_subcommand(
      "relations",
      "TRAJ against a relations file of the SLAM benchmark (Kuemmerle et al. 2009): lines "
      "`t1 t2 x y z roll pitch yaw`, the pose at t2 in the frame of the pose at t1");
  std::string traj_file;
  std::string relations_file;
  std::string relations_json;
  eval::RelationsOptions relations_options;
  relations->add_option("TRAJ", traj_file, "trajectory, `timestamp x y theta` lines")->required();
  relations->add_option("RELATIONS", relations_file, "relations file")->required();
  relations
      ->add_option("--tolerance", relations_options.tolerance,
                   "s: a relation is scored only with a pose this close to t1 and to t2")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  relations->add_option("--json", relations_json,
                        "also write the results as JSON to FILE (- for stdout)");
  RelationsBounds bounds;
  relations
      ->add_option("--max-trans", bounds.max_trans,
                   "m: exit 1 if the mean absolute translational error is above this")
      ->check(CLI::NonNegativeNumber);
  relations
      ->add_option("--max-rot", bounds.max_rot,
                   "deg: exit 1 if the mean absolute rotational error is above this")
      ->check(CLI::NonNegativeNumber);
  std::string errors_file;
  relations->add_option("--errors", errors_file,
                        "also write every relation's errors to FILE: `t1 t2 trans_m rot_deg x1 "
                        "y1 x2 y2`, the poses taken for t1 and t2");
  std::string plot_file;
  relations->add_option("--plot", plot_file,
                        "also draw FILE.png: the path from above, each relation's second pose "
                        "coloured by its translational error (green 1 cm, yellow 10 cm, red 1 "
                        "m and beyond)");
  relations->add_option("--min-used", bounds.min_used,
                        "exit 1 if fewer relations than this could be scored");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    return rc == 0 ? 0 : kBadInput;
  }
  try {
    app::setup_logging("sensornet-eval", log_level);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  }
  try {
    if (*traj) return run_traj(est_file, ref_file, json, options);
    if (*relations) {
      return run_relations(traj_file, relations_file, relations_json, errors_file, plot_file,
                           relations_options, bounds);
    }
    return kBadInput;
  } catch (const eval::TrajectoryFileError& e) {
    spdlog::error("{}", e.what());
    return kBadInput;
  } catch (const eval::RelationsFileError& e) {
    spdlog::error("{}", e.what());
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}

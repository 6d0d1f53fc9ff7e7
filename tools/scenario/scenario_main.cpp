// sensornet-scenario: a whole scenario (world, robot with FastSLAM, fixed sensors with their
// local maps, fusion_server's registration and joining) in one process, deterministically.
//   sensornet-scenario FILE.yaml --out DIR [--record FILE.mcap]
//   sensornet-scenario FILE.yaml --generate NEW.yaml [--sensors N] [--seed S] [--jamb-share F]
// The second writes a new scenario on FILE's world and robot path with N sensors placed as
// a person would mount them (sensor_placement.hpp) and checks that it loads.
// Exit codes: 0 done; 1 a failure (an output that cannot be written among them); 2 a bad
// scenario; 130/143 stopped by SIGINT/SIGTERM, after writing the outputs of the simulated
// time so far.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <functional>
#include <optional>

#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/io/atomic_file.hpp"
#include "sensornet/scenario/scenario_runner.hpp"
#include "sensornet/scenario/sensor_placement.hpp"
#include "sensornet/version.hpp"

namespace {

using namespace sensornet;

// Exit codes: 2 for a bad scenario (the message names the file and key), 1 for any other
// failure, body's own otherwise.
int exit_code_of(const std::function<int()>& body) {
  try {
    return body();
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "sensornet-scenario: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}

// --generate: a new scenario on spec's world and path, written only once it validates.
void generate_scenario(const scenario::ScenarioSpec& spec, const std::filesystem::path& generate,
                       const scenario::PlacementOptions& placement) {
  const auto world = scenario::build_world(spec);
  const auto placed = scenario::place_sensors(world, scenario::robot_path(spec, world), placement);
  const std::filesystem::path dir = generate.has_parent_path() ? generate.parent_path() : ".";
  const std::string text = scenario::scenario_yaml(spec, placed, placement, dir);
  // What is written must load and pass the same checks as a hand-written file; it is
  // written only then, whole (a temporary renamed into place).
  scenario::validate_scenario(scenario::parse_scenario(text, generate.string(), dir), *world);
  io::write_file(generate, text);
  for (const auto& s : placed) {
    std::printf("%-14s %8.3f %8.3f %7.3f  %-6s %4.1f m from the path, %3.0f %% returns\n",
                s.spec.id.c_str(), s.spec.pose.x, s.spec.pose.y, s.spec.pose.theta, s.kind.c_str(),
                s.path_distance, 100.0 * s.returns);
  }
  std::printf("wrote %s (%zu sensors, seed %llu)\n", generate.string().c_str(), placed.size(),
              static_cast<unsigned long long>(placement.seed));
}

struct RunArgs {
  std::filesystem::path out;
  std::filesystem::path record;
  bool quiet = false;
};

// The exit code: 0, or the signal's (app::Shutdown::exit_code()) when one cut the run short.
int run(const scenario::ScenarioSpec& spec, const RunArgs& args, const app::Shutdown& shutdown,
        const std::atomic<bool>& stop) {
  scenario::RunnerOptions options;
  options.record = args.record;
  options.stop = &stop;
  if (!args.quiet) {
    options.progress = [](double f, const std::string& line) {
      std::fprintf(stderr, "\r%5.1f %%  %s   ", 100.0 * f, line.c_str());
    };
  }
  const scenario::ScenarioResult r = scenario::run_scenario(spec, options);
  if (!args.quiet) std::fprintf(stderr, "\n");
  scenario::write_scenario_outputs(args.out, spec, r);
  std::printf("%-12s %-10s %10s %10s %9s %s\n", "sensor", "state", "error_mm", "heading_deg",
              "locked_s", "");
  for (const auto& s : r.sensors) {
    std::printf("%-12s %-10s ", s.id.c_str(), std::string(to_string(s.state)).c_str());
    if (s.estimate) {
      std::printf("%10.1f %10.2f ", 1e3 * s.position_error, s.heading_error * 180.0 / M_PI);
    } else {
      std::printf("%10s %10s ", "-", "-");
    }
    if (s.locked_after_s) {
      std::printf("%9.1f", *s.locked_after_s);
    } else {
      std::printf("%9s", "-");
    }
    if (s.baseline) {
      std::printf("  (original method, point-to-point ICP from the guess: %.1f mm)",
                  1e3 * s.baseline_position_error);
    }
    if (s.joint) {
      std::printf("  joint graph: %.1f mm %.2f deg (%zu submaps)", 1e3 * s.joint_position_error,
                  s.joint_heading_error * 180.0 / M_PI, s.joint->edges);
    }
    std::printf(" %s\n", s.last_rejection.c_str());
  }
  if (r.joint) {
    std::printf("joint graph: %zu sensor-submap edges of %zu matches tried, %zu finished submaps\n",
                r.joint->sensor_edges, r.joint->matches_tried, r.joint->submaps);
  }
  std::printf("wrote %s (%.1f s simulated in %.1f s)\n", args.out.string().c_str(), r.simulated_s,
              r.wall_s);
  if (!args.record.empty()) {
    std::printf("recorded %llu messages to %s\n",
                static_cast<unsigned long long>(r.recorded_messages), args.record.string().c_str());
  }
  if (!r.interrupted) return 0;
  spdlog::warn("interrupted by {}: wrote the outputs of the first {:.1f} simulated s to {}",
               shutdown.signal_name(), r.simulated_s, args.out.string());
  return shutdown.exit_code();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sensornet;
  CLI::App cli{
      "sensornet-scenario: run a scenario (deploy/scenarios/*.yaml) in one process\n"
      "Exit codes: 0 done; 1 a failure (an output that cannot be written among them, named "
      "with the reason); 2 a bad scenario; 130/143 stopped by SIGINT/SIGTERM, after writing "
      "the outputs of the simulated time so far"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::filesystem::path file;
  std::filesystem::path out = "scenario_out";
  std::string log_level = "info";
  bool quiet = false;
  std::optional<double> end_time;
  bool against_world = false;
  bool robot_backend = false;
  bool joint_graph = false;
  bool no_loop_closure = false;
  std::filesystem::path record;
  cli.add_option("scenario", file, "scenario YAML")->required()->check(CLI::ExistingFile);
  cli.add_option(
      "--out", out,
      "output directory (sensors.csv, global.*, robot_map.*, trajectory.txt, summary.json, "
      "registrations.jsonl)");
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  cli.add_flag("--quiet", quiet, "no progress line");
  cli.add_option("--end-time", end_time,
                 "stop after this many simulated seconds (overrides run.end_time_s)")
      ->check(CLI::PositiveNumber);
  cli.add_flag("--against-world", against_world,
               "register against the true world, not the robot's map (run.register_against_world)");
  cli.add_flag("--robot-backend", robot_backend,
               "the robot maps with robot_node's back end (submaps, pose graph, loop closure) on "
               "its odometry (run.robot_backend)");
  cli.add_flag("--joint-graph", joint_graph,
               "at the end, solve the back end's graph with the locked sensors in it and report "
               "both (run.joint_graph; implies --robot-backend)");
  cli.add_flag("--no-loop-closure", no_loop_closure,
               "the back end searches no loop closure (run.robot_loop_closure: false; implies "
               "--robot-backend)");
  cli.add_option("--record", record,
                 "also write what the simulated robot and sensors would publish, on the "
                 "simulated clock, to this MCAP file (the same scenario gives the same bytes)");
  std::filesystem::path generate;
  scenario::PlacementOptions placement;
  cli.add_option("--generate", generate,
                 "write a new scenario to this file instead of running: the scenario's world and "
                 "robot path with --sensors sensors on walls and in corners, facing into the "
                 "rooms, near the path, spread over the building, no guesses");
  cli.add_option("--sensors", placement.count, "sensors to place (--generate)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cli.add_option("--seed", placement.seed, "placement seed (--generate)")->capture_default_str();
  cli.add_option("--jamb-share", placement.jamb_share,
                 "share of the sensors placed beside door jambs, after the corners (--generate; "
                 "0: none looked for)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  // A run stops on SIGINT/SIGTERM between steps and writes what it has; --generate has
  // nothing to keep and dies on them as usual. Before any thread starts (app/shutdown.hpp).
  std::optional<app::Shutdown> shutdown;
  std::atomic<bool> stop{false};
  if (generate.empty()) {
    shutdown.emplace();
    shutdown->on_request([&] { stop = true; });
  }
  app::setup_logging("sensornet-scenario", log_level);

  return exit_code_of([&] {
    scenario::ScenarioSpec spec = scenario::load_scenario(
        file, generate.empty() ? scenario::SensorList::kRequired : scenario::SensorList::kOptional);
    if (!generate.empty()) {
      generate_scenario(spec, generate, placement);
      return 0;
    }
    if (end_time) spec.run.end_time_s = *end_time;
    if (against_world) spec.run.register_against_world = true;
    if (robot_backend || joint_graph || no_loop_closure) spec.run.robot_backend = true;
    if (joint_graph) spec.run.joint_graph = true;
    if (no_loop_closure) spec.run.robot_loop_closure = false;
    return run(spec, {out, record, quiet}, *shutdown, stop);
  });
}

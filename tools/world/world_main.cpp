// sensornet-world: builds a simulation world (ground-truth map) and writes it as
// map_server PGM + YAML and PNG: from a corrected CARMEN log, or a generated one.
//   sensornet-world --carmen intel-corrected.log.gz --out DIR [--resolution 0.05]
//   sensornet-world --rooms-loop --out DIR [--name rooms-loop]   (the original experiment's
//                                                                 loop of rooms)
//   sensornet-world --carmen RAW.log.gz --trajectory TRAJ.txt --corrected FILE.log.gz --out DIR
//     (a raw log's scans at robot_node's optimised poses: a corrected log, then its world;
//      tools/world/corrected_log.hpp)

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <filesystem>

#include "corrected_log.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mapping/map_render.hpp"
#include "sensornet/robot_node/carmen_input.hpp"
#include "sensornet/version.hpp"
#include "sensornet/worlds/carmen_world.hpp"
#include "sensornet/worlds/rooms_loop_world.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  CLI::App cli{
      "Build a simulation world (PGM + YAML and PNG) from a corrected CARMEN log, "
      "or generate one"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  cli.footer(
      "Exit codes: 0 done; 1 a failure (named); 2 a bad command line; 130/143 stopped by "
      "SIGINT/SIGTERM (a world of part of the log is no ground truth: nothing is written)");
  std::filesystem::path log;
  bool rooms_loop = false;
  std::filesystem::path out = "world";
  std::string name = "world";
  worlds::CarmenWorldOptions options;
  std::string log_level = "info";
  auto* carmen_opt = cli.add_option("--carmen", log, "corrected CARMEN log (.log or .log.gz)")
                         ->check(CLI::ExistingFile);
  auto* rooms_opt = cli.add_flag("--rooms-loop", rooms_loop,
                                 "generate the loop of rooms of the original experiment "
                                 "(deploy/scenarios/worlds/rooms-loop.*)");
  carmen_opt->excludes(rooms_opt);
  std::filesystem::path trajectory;
  std::filesystem::path corrected;
  auto* traj_opt = cli.add_option("--trajectory", trajectory,
                                  "with --carmen RAW: the robot's pose at each scan (robot_node's "
                                  "trajectory.txt); the world is RAW's scans at these poses")
                       ->check(CLI::ExistingFile)
                       ->needs(carmen_opt);
  cli.add_option("--corrected", corrected,
                 "with --trajectory: write RAW's scans at its poses here as a corrected CARMEN "
                 "log (.log or .log.gz), the file a scenario's world.carmen takes")
      ->needs(traj_opt)
      ->required(false);
  cli.add_option("--out", out, "output directory");
  cli.add_option("--name", name, "file stem: NAME.pgm, NAME.yaml, NAME.png");
  cli.add_option("--resolution", options.resolution, "m per cell (--carmen)")
      ->check(CLI::Range(0.01, 1.0));
  cli.add_option("--range-cutoff", options.range_cutoff, "m: longer returns are ignored (--carmen)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  CLI11_PARSE(cli, argc, argv);
  // SIGINT/SIGTERM stop the mapping between scans; the old world files stay as they were.
  // Before any thread starts (app/shutdown.hpp).
  app::Shutdown shutdown;
  std::atomic<bool> stop{false};
  shutdown.on_request([&] { stop = true; });
  options.stop = [&] { return stop.load(); };
  try {
    app::setup_logging("sensornet-world", log_level);
    if (log.empty() && !rooms_loop) {
      spdlog::critical("give --carmen LOG or --rooms-loop");
      return 2;
    }
    OccupancyGrid map;
    if (rooms_loop) {
      map = worlds::rooms_loop_grid();
    } else {
      options.progress = [](double f) { std::fprintf(stderr, "\rmapping %5.1f %%", 100.0 * f); };
      if (!trajectory.empty()) {
        if (corrected.empty()) corrected = out / (name + "-corrected.log.gz");
        std::filesystem::create_directories(std::filesystem::absolute(corrected).parent_path());
        logs::ReaderOptions read;
        read.read_params = true;
        const logs::ScanLog raw = logs::read_log(log, read);
        // The laser's mounting as robot_node found it (config aside): the trajectory is
        // the robot's.
        const robot_node::CarmenInput in = robot_node::prepare_carmen_input(raw, Pose2D{});
        const worlds::CorrectedLogStats st = worlds::write_corrected_log(
            raw, eval::read_trajectory(trajectory), in.mounting, corrected);
        spdlog::info(
            "{}: {} scans at the trajectory's poses ({} without one), mounting ({}) {:.3f} "
            "{:.3f} {:.4f}",
            corrected.string(), st.scans, st.without_pose, in.mounting_source, in.mounting.x,
            in.mounting.y, in.mounting.theta);
        log = corrected;
      }
      map = worlds::map_carmen_log(log, options);
      std::fprintf(stderr, "\n");
    }
    std::filesystem::create_directories(out);
    const auto yaml = out / (name + ".yaml");
    mapping::save_map(map, yaml);
    mapping::render_map_png(map, out / (name + ".png"));
    spdlog::info("{} x {} cells at {} m, origin ({:.2f}, {:.2f}): wrote {}, .pgm, .png", map.width,
                 map.height, map.resolution, map.origin.x, map.origin.y, yaml.string());
    return 0;
  } catch (const worlds::Stopped& e) {
    std::fprintf(stderr, "\n");
    spdlog::warn("{} by {}: a world of part of the log is no ground truth, nothing written",
                 e.what(), shutdown.signal_name());
    return shutdown.exit_code();
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}

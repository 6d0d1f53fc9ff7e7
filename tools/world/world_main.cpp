// sensornet-world: builds a simulation world (ground-truth map) from a corrected
// CARMEN log and writes it as map_server PGM + YAML and PNG.
//   sensornet-world --carmen intel-corrected.log.gz --out DIR [--resolution 0.05]

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "sensornet/app/logging.hpp"
#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mapping/map_render.hpp"
#include "sensornet/version.hpp"
#include "sensornet/worlds/carmen_world.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  CLI::App cli{"Build a simulation world from a corrected CARMEN log (PGM + YAML and PNG)"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::filesystem::path log;
  std::filesystem::path out = "world";
  worlds::CarmenWorldOptions options;
  std::string log_level = "info";
  cli.add_option("--carmen", log, "corrected CARMEN log (.log or .log.gz)")
      ->required()
      ->check(CLI::ExistingFile);
  cli.add_option("--out", out, "output directory (world.pgm, world.yaml, world.png)");
  cli.add_option("--resolution", options.resolution, "m per cell")->check(CLI::Range(0.01, 1.0));
  cli.add_option("--range-cutoff", options.range_cutoff, "m: longer returns are ignored")
      ->check(CLI::PositiveNumber);
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  CLI11_PARSE(cli, argc, argv);
  try {
    app::setup_logging("sensornet-world", log_level);
    options.progress = [](double f) { std::fprintf(stderr, "\rmapping %5.1f %%", 100.0 * f); };
    const OccupancyGrid map = worlds::map_carmen_log(log, options);
    std::fprintf(stderr, "\n");
    std::filesystem::create_directories(out);
    mapping::save_map(map, out / "world.yaml");
    mapping::render_map_png(map, out / "world.png");
    spdlog::info("{} x {} cells at {} m, origin ({:.2f}, {:.2f}): wrote {}/world.yaml, .pgm, .png",
                 map.width, map.height, map.resolution, map.origin.x, map.origin.y, out.string());
    return 0;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}

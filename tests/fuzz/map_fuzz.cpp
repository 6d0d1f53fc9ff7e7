// The map reader (common/mapping, map_io.hpp) on an arbitrary map_server YAML and PGM image.
// The input: the YAML text up to the first NUL byte, then the bytes of map.pgm (the image a
// seed's YAML names; names with a '/' are refused, so the target reads only its own files).
// load_map either returns a grid consistent with its size or throws MapFileError; a grid it
// returns saves (when its resolution and origin are valid) and loads back cell for cell.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>

#include "fuzz_support.hpp"
#include "sensornet/mapping/map_io.hpp"

namespace mapping = sensornet::mapping;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const sensornet::fuzz::ScratchDir dir("map");
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = all.find('\0');
  const std::string_view yaml = all.substr(0, nul);
  if (yaml.find('/') != std::string_view::npos) return 0;
  const std::span<const uint8_t> image =
      nul == std::string_view::npos ? std::span<const uint8_t>()
                                    : std::span<const uint8_t>(data + nul + 1, size - nul - 1);
  const auto yaml_path = dir.write("map.yaml", std::span<const uint8_t>(data, yaml.size()));
  dir.write("map.pgm", image);

  sensornet::OccupancyGrid grid;
  try {
    grid = mapping::load_map(yaml_path);
  } catch (const mapping::MapFileError&) {
    return 0;
  }
  if (grid.data.size() != std::size_t{grid.width} * grid.height) {
    std::fprintf(stderr, "map: %ux%u grid with %zu cells\n", grid.width, grid.height,
                 grid.data.size());
    std::abort();
  }
  for (const int8_t v : grid.data) {
    if (v < -1 || v > 100) {
      std::fprintf(stderr, "map: cell value %d\n", int{v});
      std::abort();
    }
  }
  try {
    mapping::save_map(grid, dir.path() / "again.yaml");
  } catch (const mapping::MapFileError&) {
    return 0;  // e.g. a resolution or an origin save_map refuses
  }
  const sensornet::OccupancyGrid back = mapping::load_map(dir.path() / "again.yaml");
  if (back.width != grid.width || back.height != grid.height || back.data != grid.data) {
    std::fprintf(stderr, "map: a loaded map does not save and load back to the same cells\n");
    std::abort();
  }
  return 0;
}

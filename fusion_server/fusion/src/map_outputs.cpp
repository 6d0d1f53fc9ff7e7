#include "sensornet/fusion/map_outputs.hpp"

#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mapping/map_render.hpp"

namespace sensornet::fusion {

void write_global_map_files(const std::filesystem::path& dir, const OccupancyGrid& global,
                            const std::map<std::string, SensorRecord>& sensors,
                            const std::string& stem) {
  std::filesystem::create_directories(dir);
  mapping::save_map(global, dir / (stem + ".yaml"));
  mapping::RenderOptions render;
  // Small maps are hard to read at one pixel per cell.
  render.pixels_per_cell = global.width < 600 && global.height < 600 ? 3 : 2;
  for (const auto& [id, s] : sensors) {
    if (!s.has_estimate) continue;
    const std::string label = s.state == RegistrationState::kLocked
                                  ? id
                                  : id + " (" + std::string(to_string(s.state)) + ")";
    render.markers.push_back({s.estimate.pose, label});
  }
  mapping::render_map_png(global, dir / (stem + ".png"), render);
}

}  // namespace sensornet::fusion

#pragma once
// Render an OccupancyGrid as a picture for people: a PNG of the global map with the sensor
// poses drawn on it. Distinct from map_io (which writes the exact map_server files): here
// the grid may be scaled up, coloured and annotated, and nothing is meant to be read back.
//
// Orientation is the map_server one: the image's top row is the grid's highest y, +x to
// the right. Markers are placed through GridGeometry, so a map origin yaw is honoured.
//
// The result is a plain pixel buffer so callers (and the Raspberry Pi build) do not need
// OpenCV headers; OpenCV does the drawing and the PNG encoding inside the library.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/occupancy_grid.hpp"

namespace sensornet::mapping {

struct MapMarker {
  Pose2D pose;        // map frame; drawn as a circle with an arrow along theta
  std::string label;  // drawn next to it (ASCII); may be empty
};

struct RenderOptions {
  bool colour = true;       // false: 8-bit grey in the map file's grey levels (map_io.hpp)
  int pixels_per_cell = 1;  // integer upscaling, >= 1
  int marker_radius_px = 6;
  std::vector<MapMarker> markers;
};

// Colours (BGR) used by the colour mode; grey mode uses occupancy_to_pixel().
inline constexpr uint8_t kRenderUnknownBgr[3] = {200, 180, 160};  // blue-grey
inline constexpr uint8_t kRenderMarkerBgr[3] = {0, 0, 230};       // red
// Known cells are grey levels 255 - round(2.55 * v): free white, occupied black.

struct RenderedImage {
  int width = 0;
  int height = 0;
  int channels = 0;             // 1 (grey) or 3 (BGR)
  std::vector<uint8_t> pixels;  // row-major, top row first, interleaved channels
  uint8_t at(int x, int y, int channel = 0) const {
    return pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                   static_cast<std::size_t>(x)) *
                      static_cast<std::size_t>(channels) +
                  static_cast<std::size_t>(channel)];
  }
};

// Throws std::invalid_argument for an inconsistent grid or options.
RenderedImage render_map(const OccupancyGrid& grid, const RenderOptions& options = {});
// Written whole or not at all (sensornet/io/atomic_file.hpp): throws std::runtime_error
// (io::FileError for the file system's refusals) naming the file and the reason.
void write_png(const RenderedImage& image, const std::filesystem::path& png_path);
inline void render_map_png(const OccupancyGrid& grid, const std::filesystem::path& png_path,
                           const RenderOptions& options = {}) {
  write_png(render_map(grid, options), png_path);
}

}  // namespace sensornet::mapping

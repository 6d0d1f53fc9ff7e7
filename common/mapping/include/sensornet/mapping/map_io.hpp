#pragma once
// Map files in the ROS map_server format: a YAML description plus an image.
//
//   image: office.pgm          # relative to the YAML file's folder (or absolute)
//   mode: trinary              # optional: trinary (default) | scale | raw
//   resolution: 0.05           # metres per cell
//   origin: [x, y, yaw]        # pose of the lower-left corner of cell (0,0)
//   negate: 0
//   occupied_thresh: 0.65
//   free_thresh: 0.196
//   sensornet_encoding: exact_occupancy_v1   # optional, written by save_map (see below)
//
// The image's top row is the grid's highest y (images are stored top-down, grids
// bottom-up), so rows are flipped on the way in and out.
//
// Pixel encoding written by save_map (sensornet_encoding: exact_occupancy_v1):
//   unknown (-1)  -> 205
//   v in 0..100   -> round(2.54 * (100 - v)), i.e. (254 * (100 - v) + 50) / 100 in integers
// so 0 -> 254, 100 -> 0 and consecutive values are >= 2 grey levels apart: the code is
// invertible (pixel_to_occupancy rounds (254 - pixel) / 2.54) and never produces 205
// (v = 19 -> 206, v = 20 -> 203). A plain map_server that ignores the extension key and
// reads the file as `mode: trinary` still gets the right classes: v <= 19 gives a pixel
// >= 206, p = (255 - pixel) / 255 < 0.196 -> free; v >= 65 gives a pixel <= 89, p > 0.65 ->
// occupied; 20..64 and unknown -> unknown. (map_server's own `mode: scale` is not used: for a
// PGM, which has no alpha channel, it would read 205 as "almost free" instead of unknown.)
// load_map applies that exact inverse when the key is present, and map_server's rules
// otherwise:
//   trinary: p = (255 - pixel) / 255 (p = pixel / 255 with negate: 1);
//            p > occupied_thresh -> 100, p < free_thresh -> 0, else -1
//   scale:   as trinary, but between the thresholds round(100 * (p - free) / (occ - free)),
//            and a pixel with alpha < 255 -> -1
//   raw:     value = pixel for pixels 0..100, -1 otherwise (negate ignored)
// Colour images are read as the mean of their colour channels, as map_server does.
//
// Errors are MapFileError (a std::runtime_error) whose message names the file and the key
// or what is wrong with it.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "sensornet/messages/occupancy_grid.hpp"

namespace sensornet::mapping {

class MapFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MapImageFormat : uint8_t { kPgm, kPng };

// An image as 8-bit rows top-down: grey (the mean of the colour channels) plus alpha (255
// where the image has none).
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> grey;
  std::vector<uint8_t> alpha;
};

// Images other than binary PGM. map_io reads and writes binary PGM itself, so the sensor
// node needs no image library; sensornet_mapio's opencv_image_codec() (map_png.hpp) reads
// PNG and whatever else OpenCV decodes, and writes PNG. Both throw MapFileError.
class ImageCodec {
 public:
  virtual ~ImageCodec() = default;
  virtual GreyImage read(const std::filesystem::path& file) const = 0;
  // `pixels`: width * height grey values, rows top-down.
  virtual void write_png(const std::filesystem::path& file, int width, int height,
                         const std::vector<uint8_t>& pixels) const = 0;
};

struct MapSaveOptions {
  MapImageFormat format = MapImageFormat::kPgm;  // binary PGM (P5), or 8-bit grey PNG
  const ImageCodec* codec = nullptr;             // required for kPng
};

// The exact pixel code above. occupancy_to_pixel requires v in -1..100 (others: 205).
uint8_t occupancy_to_pixel(int8_t value);
int8_t pixel_to_occupancy(uint8_t pixel);

// Writes `yaml_path` and the image next to it (`<stem>.pgm` / `<stem>.png`); the YAML
// names the image relatively. Throws MapFileError for an inconsistent grid (size, values
// outside -1..100, bad resolution) or an I/O failure.
void save_map(const OccupancyGrid& grid, const std::filesystem::path& yaml_path,
              const MapSaveOptions& options = {});

// Reads a map_server YAML and its image: binary PGM, or anything `codec` decodes (none
// given: PGM only). The result has resolution, width, height, origin (with yaw) and data
// set; header and map_id empty.
OccupancyGrid load_map(const std::filesystem::path& yaml_path, const ImageCodec* codec = nullptr);

}  // namespace sensornet::mapping

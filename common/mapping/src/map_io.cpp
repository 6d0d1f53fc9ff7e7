#include "sensornet/mapping/map_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "sensornet/io/atomic_file.hpp"

namespace sensornet::mapping {
namespace {

namespace fs = std::filesystem;

constexpr const char* kEncodingKey = "sensornet_encoding";
constexpr const char* kEncodingValue = "exact_occupancy_v1";
constexpr uint8_t kUnknownPixel = 205;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw MapFileError(file.string() + ": " + what);
}

// Shortest text that parses back to the same double (std::to_chars round-trip guarantee).
std::string exact(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return {buf.data(), res.ptr};
}

void check_grid(const OccupancyGrid& grid, const fs::path& file) {
  if (!(std::isfinite(grid.resolution) && grid.resolution > 0.0)) {
    fail(file, "cannot save a grid with resolution " + exact(grid.resolution));
  }
  if (grid.width == 0 || grid.height == 0) fail(file, "cannot save an empty grid");
  if (grid.data.size() != std::size_t{grid.width} * grid.height) {
    fail(file, "grid data has " + std::to_string(grid.data.size()) + " cells, width*height = " +
                   std::to_string(std::size_t{grid.width} * grid.height));
  }
  if (!(std::isfinite(grid.origin.x) && std::isfinite(grid.origin.y) &&
        std::isfinite(grid.origin.theta))) {
    fail(file, "cannot save a grid with a non-finite origin");
  }
  for (std::size_t i = 0; i < grid.data.size(); ++i) {
    if (grid.data[i] < -1 || grid.data[i] > 100) {
      fail(file, "cell (" + std::to_string(i % grid.width) + ", " + std::to_string(i / grid.width) +
                     ") has value " + std::to_string(int{grid.data[i]}) + ", expected -1..100");
    }
  }
}

// Binary PGM read by hand rather than through OpenCV so that a truncated or otherwise
// inconsistent file is reported as exactly that, with the sizes (OpenCV 4.6's imread just
// returns an empty image and prints the reason to stderr).
GreyImage read_binary_pgm(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open image");
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::size_t pos = 2;  // after "P5"
  auto next_number = [&](const char* what) -> long {
    for (;;) {  // whitespace and '#' comments
      while (pos < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
      if (pos < bytes.size() && bytes[pos] == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
        continue;
      }
      break;
    }
    long value = 0;
    const auto res = std::from_chars(bytes.data() + pos, bytes.data() + bytes.size(), value);
    if (res.ec != std::errc{} || value <= 0) fail(file, std::string("bad PGM header: ") + what);
    pos = static_cast<std::size_t>(res.ptr - bytes.data());
    return value;
  };
  const long width = next_number("width");
  const long height = next_number("height");
  const long maxval = next_number("maxval");
  if (maxval != 255) fail(file, "PGM maxval " + std::to_string(maxval) + " (only 8-bit, 255)");
  if (width > (1L << 20) || height > (1L << 20)) fail(file, "PGM too large");
  if (pos >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[pos]))) {
    fail(file, "bad PGM header: no whitespace after maxval");
  }
  ++pos;
  const auto expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t available = bytes.size() - pos;
  if (available < expected) {
    fail(file, "truncated PGM: " + std::to_string(width) + "x" + std::to_string(height) +
                   " needs " + std::to_string(expected) + " bytes of pixels, found " +
                   std::to_string(available));
  }
  GreyImage img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  const auto* first = reinterpret_cast<const uint8_t*>(bytes.data() + pos);
  img.grey.assign(first, first + expected);
  img.alpha.assign(expected, 255);
  return img;
}

GreyImage read_image(const fs::path& file, const ImageCodec* codec) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) fail(file, "image file missing");
  {
    std::ifstream in(file, std::ios::binary);
    std::array<char, 2> magic{};
    in.read(magic.data(), 2);
    if (in && magic[0] == 'P' && magic[1] == '5') return read_binary_pgm(file);
  }
  if (codec == nullptr) {
    fail(file, "not a binary PGM (P5), and no image codec was given to read other formats");
  }
  return codec->read(file);
}

// The file whole or not at all (sensornet/io/atomic_file.hpp), failures as MapFileError.
void write_output(const fs::path& file, std::string_view bytes) {
  try {
    io::write_file(file, bytes);
  } catch (const io::FileError& e) {
    throw MapFileError(e.what());
  }
}

void write_binary_pgm(const fs::path& file, int width, int height,
                      const std::vector<uint8_t>& pixels) {
  std::string bytes = "P5\n" + std::to_string(width) + ' ' + std::to_string(height) + "\n255\n";
  bytes.append(reinterpret_cast<const char*>(pixels.data()), pixels.size());
  write_output(file, bytes);
}

double scalar(const YAML::Node& node, const fs::path& file, const char* key) {
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    fail(file, std::string("key '") + key + "' is not a number");
  }
}

std::string text(const YAML::Node& node, const fs::path& file, const std::string& key) {
  try {
    return node.as<std::string>();
  } catch (const YAML::Exception&) {
    fail(file, "key '" + key + "' is not a string");
  }
}

}  // namespace

uint8_t occupancy_to_pixel(int8_t value) {
  if (value < 0 || value > 100) return kUnknownPixel;
  return static_cast<uint8_t>((254 * (100 - value) + 50) / 100);
}

int8_t pixel_to_occupancy(uint8_t pixel) {
  if (pixel == kUnknownPixel) return OccupancyGrid::kUnknown;
  if (pixel >= 254) return 0;
  // v = 100 - round(pixel / 2.54) = 100 - round(100 * pixel / 254)
  return static_cast<int8_t>(100 - (100 * pixel + 127) / 254);
}

void save_map(const OccupancyGrid& grid, const fs::path& yaml_path, const MapSaveOptions& options) {
  check_grid(grid, yaml_path);
  const bool png = options.format == MapImageFormat::kPng;
  fs::path image_path = yaml_path;
  image_path.replace_extension(png ? ".png" : ".pgm");
  if (image_path == yaml_path) fail(yaml_path, "YAML path must not end in the image extension");

  const auto w = static_cast<int>(grid.width);
  const auto h = static_cast<int>(grid.height);
  std::vector<uint8_t> pixels(grid.data.size());
  for (int r = 0; r < h; ++r) {  // image row r = grid row h-1-r
    const auto src = static_cast<std::size_t>(h - 1 - r) * grid.width;
    const auto dst = static_cast<std::size_t>(r) * grid.width;
    for (std::size_t x = 0; x < grid.width; ++x) {
      pixels[dst + x] = occupancy_to_pixel(grid.data[src + x]);
    }
  }
  if (png) {
    if (options.codec == nullptr) fail(image_path, "no image codec was given to write PNG");
    options.codec->write_png(image_path, w, h, pixels);
  } else {
    write_binary_pgm(image_path, w, h, pixels);
  }

  // The image first: a YAML file only ever names an image that is there in full.
  std::ostringstream out;
  out << "image: " << image_path.filename().string() << "\n"
      << "mode: trinary\n"
      << "resolution: " << exact(grid.resolution) << "\n"
      << "origin: [" << exact(grid.origin.x) << ", " << exact(grid.origin.y) << ", "
      << exact(grid.origin.theta) << "]\n"
      << "negate: 0\n"
      << "occupied_thresh: 0.65\n"
      << "free_thresh: 0.196\n"
      << kEncodingKey << ": " << kEncodingValue << "\n";
  write_output(yaml_path, out.view());
}

OccupancyGrid load_map(const fs::path& yaml_path, const ImageCodec* codec) {
  YAML::Node loaded;
  try {
    loaded = YAML::LoadFile(yaml_path.string());
  } catch (const YAML::BadFile&) {
    fail(yaml_path, "cannot open map YAML");
  } catch (const YAML::Exception& e) {
    fail(yaml_path, std::string("YAML syntax error: ") + e.what());
  }
  const YAML::Node& root = loaded;  // const: operator[] must not insert keys
  if (!root.IsMap()) fail(yaml_path, "top level is not a mapping");

  static const std::set<std::string> kKnown = {"image",       "mode",      "resolution",
                                               "origin",      "negate",    "occupied_thresh",
                                               "free_thresh", kEncodingKey};
  for (const auto& kv : root) {
    const std::string key = text(kv.first, yaml_path, "(key)");
    if (kKnown.count(key) == 0) fail(yaml_path, "unknown key '" + key + "'");
  }
  for (const char* key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    if (!root[key]) fail(yaml_path, std::string("missing key '") + key + "'");
  }

  OccupancyGrid grid;
  grid.resolution = scalar(root["resolution"], yaml_path, "resolution");
  if (!(std::isfinite(grid.resolution) && grid.resolution > 0.0)) {
    fail(yaml_path, "key 'resolution' must be > 0, got " + exact(grid.resolution));
  }
  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3) {
    fail(yaml_path, "key 'origin' must be a list [x, y, yaw]");
  }
  grid.origin.x = scalar(origin[0], yaml_path, "origin");
  grid.origin.y = scalar(origin[1], yaml_path, "origin");
  grid.origin.theta = scalar(origin[2], yaml_path, "origin");
  if (!(std::isfinite(grid.origin.x) && std::isfinite(grid.origin.y) &&
        std::isfinite(grid.origin.theta))) {
    fail(yaml_path, "key 'origin' must be finite");
  }
  const double negate_value = scalar(root["negate"], yaml_path, "negate");
  if (negate_value != 0.0 && negate_value != 1.0) {
    fail(yaml_path, "key 'negate' must be 0 or 1, got " + exact(negate_value));
  }
  const bool negate = negate_value == 1.0;
  const double occ = scalar(root["occupied_thresh"], yaml_path, "occupied_thresh");
  const double free = scalar(root["free_thresh"], yaml_path, "free_thresh");
  if (!(occ >= 0.0 && occ <= 1.0)) {
    fail(yaml_path, "key 'occupied_thresh' must be in [0, 1], got " + exact(occ));
  }
  if (!(free >= 0.0 && free <= 1.0 && free < occ)) {
    fail(yaml_path, "key 'free_thresh' must be in [0, occupied_thresh), got " + exact(free));
  }
  std::string mode = "trinary";
  if (root["mode"]) {
    mode = text(root["mode"], yaml_path, "mode");
    if (mode != "trinary" && mode != "scale" && mode != "raw") {
      fail(yaml_path, "key 'mode' must be trinary, scale or raw, got '" + mode + "'");
    }
  }
  bool exact_encoding = false;
  if (root[kEncodingKey]) {
    const std::string value = text(root[kEncodingKey], yaml_path, kEncodingKey);
    if (value != kEncodingValue) {
      fail(yaml_path, std::string("key '") + kEncodingKey + "' must be " + kEncodingValue +
                          ", got '" + value + "'");
    }
    exact_encoding = true;
  }
  const YAML::Node image_node = root["image"];
  const std::string image_name = image_node.IsScalar() ? text(image_node, yaml_path, "image") : "";
  if (image_name.empty()) fail(yaml_path, "key 'image' must be a file name");
  fs::path image_path = image_name;
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;

  const GreyImage img = read_image(image_path, codec);
  grid.width = static_cast<uint32_t>(img.width);
  grid.height = static_cast<uint32_t>(img.height);
  grid.data.resize(img.grey.size());
  for (int r = 0; r < img.height; ++r) {
    const auto src_row = static_cast<std::size_t>(r) * grid.width;
    const auto dst_row = static_cast<std::size_t>(img.height - 1 - r) * grid.width;
    for (std::size_t x = 0; x < grid.width; ++x) {
      const uint8_t raw = img.grey[src_row + x];
      const uint8_t px = negate ? static_cast<uint8_t>(255 - raw) : raw;
      int8_t value = OccupancyGrid::kUnknown;
      if (exact_encoding) {
        value = pixel_to_occupancy(px);
      } else if (mode == "raw") {
        value = raw <= 100 ? static_cast<int8_t>(raw) : OccupancyGrid::kUnknown;
      } else {
        const double p = (255.0 - px) / 255.0;
        if (mode == "scale" && img.alpha[src_row + x] < 255) {
          value = OccupancyGrid::kUnknown;
        } else if (p > occ) {
          value = OccupancyGrid::kOccupied;
        } else if (p < free) {
          value = OccupancyGrid::kFree;
        } else if (mode == "scale") {
          value = static_cast<int8_t>(std::lround(100.0 * (p - free) / (occ - free)));
        }
      }
      grid.data[dst_row + x] = value;
    }
  }
  return grid;
}

}  // namespace sensornet::mapping

#include "sensornet/mapping/map_render.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string_view>

#include "sensornet/io/atomic_file.hpp"
#include "sensornet/mapping/grid_geometry.hpp"
#include "sensornet/mapping/map_io.hpp"

namespace sensornet::mapping {
namespace {

uint8_t grey_of(int8_t v) { return static_cast<uint8_t>(255 - (255 * v + 50) / 100); }

}  // namespace

RenderedImage render_map(const OccupancyGrid& grid, const RenderOptions& options) {
  if (options.pixels_per_cell < 1 || options.pixels_per_cell > 64) {
    throw std::invalid_argument("RenderOptions.pixels_per_cell must be in [1, 64], got " +
                                std::to_string(options.pixels_per_cell));
  }
  if (options.marker_radius_px < 1) {
    throw std::invalid_argument("RenderOptions.marker_radius_px must be >= 1");
  }
  if (grid.width == 0 || grid.height == 0 ||
      grid.data.size() != std::size_t{grid.width} * grid.height) {
    throw std::invalid_argument("render_map: grid data size does not match width*height");
  }
  const GridGeometry geometry(grid.resolution, grid.origin, static_cast<int>(grid.width),
                              static_cast<int>(grid.height));
  const int s = options.pixels_per_cell;
  const int w = geometry.width() * s;
  const int h = geometry.height() * s;
  const int type = options.colour ? CV_8UC3 : CV_8UC1;
  cv::Mat image(h, w, type);
  for (int gy = 0; gy < geometry.height(); ++gy) {
    for (int gx = 0; gx < geometry.width(); ++gx) {
      const int8_t v = grid.data[geometry.index({gx, gy})];
      cv::Scalar colour;
      if (options.colour) {
        if (v < 0 || v > 100) {
          colour = cv::Scalar(kRenderUnknownBgr[0], kRenderUnknownBgr[1], kRenderUnknownBgr[2]);
        } else {
          const uint8_t g = grey_of(v);
          colour = cv::Scalar(g, g, g);
        }
      } else {
        colour = cv::Scalar(occupancy_to_pixel(v));
      }
      const int top = (geometry.height() - 1 - gy) * s;
      cv::rectangle(image, cv::Rect(gx * s, top, s, s), colour, cv::FILLED);
    }
  }
  const cv::Scalar marker_colour =
      options.colour ? cv::Scalar(kRenderMarkerBgr[0], kRenderMarkerBgr[1], kRenderMarkerBgr[2])
                     : cv::Scalar(0);
  for (const MapMarker& m : options.markers) {
    if (!(std::isfinite(m.pose.x) && std::isfinite(m.pose.y) && std::isfinite(m.pose.theta))) {
      continue;
    }
    const Point2D g = geometry.world_to_grid({m.pose.x, m.pose.y});
    const double px = g.x * s;
    const double py = (geometry.height() - g.y) * s;  // image y grows downwards
    if (std::abs(px) > 1e6 || std::abs(py) > 1e6) continue;
    const double heading = m.pose.theta - grid.origin.theta;
    const double r = options.marker_radius_px;
    const cv::Point centre(static_cast<int>(std::lround(px)), static_cast<int>(std::lround(py)));
    const cv::Point tip(static_cast<int>(std::lround(px + 2.0 * r * std::cos(heading))),
                        static_cast<int>(std::lround(py - 2.0 * r * std::sin(heading))));
    cv::circle(image, centre, options.marker_radius_px, marker_colour, 2, cv::LINE_AA);
    cv::arrowedLine(image, centre, tip, marker_colour, 2, cv::LINE_AA, 0, 0.35);
    if (!m.label.empty()) {
      cv::putText(image, m.label, centre + cv::Point(options.marker_radius_px + 2, -4),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, marker_colour, 1, cv::LINE_AA);
    }
  }
  RenderedImage out;
  out.width = w;
  out.height = h;
  out.channels = image.channels();
  out.pixels.assign(image.datastart, image.dataend);
  return out;
}

void write_png(const RenderedImage& image, const std::filesystem::path& png_path) {
  if ((image.channels != 1 && image.channels != 3) || image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) *
                                 static_cast<std::size_t>(image.height) *
                                 static_cast<std::size_t>(image.channels)) {
    throw std::invalid_argument("write_png: inconsistent image");
  }
  const cv::Mat mat(image.height, image.width, image.channels == 1 ? CV_8UC1 : CV_8UC3,
                    const_cast<uint8_t*>(image.pixels.data()));
  // Encoded in memory, then written whole (imwrite would truncate the old file first and
  // report no reason).
  std::vector<uint8_t> png;
  bool ok = false;
  try {
    ok = cv::imencode(".png", mat, png);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(png_path.string() + ": cannot encode PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(png_path.string() + ": cannot encode PNG");
  io::write_file(png_path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace sensornet::mapping

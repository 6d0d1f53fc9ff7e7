#include "sensornet/mapping/map_render.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace sensornet::mapping {
namespace {

OccupancyGrid sample_grid() {
  OccupancyGrid g;
  g.resolution = 0.1;
  g.width = 20;
  g.height = 10;
  g.origin = {0.0, 0.0, 0.0};
  g.data.assign(200, 0);
  g.data[0] = 100;               // cell (0, 0): bottom-left
  g.data[19 * 1 + 9 * 20] = -1;  // cell (19, 9): top-right
  g.data[5 + 2 * 20] = 50;       // cell (5, 2)
  return g;
}

TEST(MappingRender, GreyUsesMapFileLevelsAndFlipsRows) {
  RenderOptions opt;
  opt.colour = false;
  opt.pixels_per_cell = 2;
  const RenderedImage img = render_map(sample_grid(), opt);
  ASSERT_EQ(img.width, 40);
  ASSERT_EQ(img.height, 20);
  ASSERT_EQ(img.channels, 1);
  EXPECT_EQ(img.at(0, 19), 0);  // cell (0,0) occupied, bottom-left
  EXPECT_EQ(img.at(1, 18), 0);
  EXPECT_EQ(img.at(39, 0), 205);   // cell (19,9) unknown, top-right
  EXPECT_EQ(img.at(10, 15), 127);  // cell (5,2): image rows 14..15 (20 - 2*3 .. )
  EXPECT_EQ(img.at(20, 10), 254);  // free
}

TEST(MappingRender, ColourMarkersLandAtTheirPose) {
  RenderOptions opt;
  opt.pixels_per_cell = 4;
  opt.marker_radius_px = 5;
  opt.markers = {{{1.0, 0.5, 0.0}, "s1"}};  // grid (10, 5) -> image (40, 20)
  const RenderedImage img = render_map(sample_grid(), opt);
  ASSERT_EQ(img.channels, 3);
  EXPECT_EQ(img.at(2, 38, 0), 0);  // occupied black (cell (0,0) at image rows 36..39)
  EXPECT_EQ(img.at(79, 0, 0), kRenderUnknownBgr[0]);
  EXPECT_EQ(img.at(79, 0, 2), kRenderUnknownBgr[2]);
  // The arrow runs from the centre along +x: pixels right of the centre are red.
  EXPECT_GT(img.at(47, 20, 2), 150);
  EXPECT_LT(img.at(47, 20, 0), 100);
  // Left of the circle (and no arrow there): untouched free white.
  EXPECT_EQ(img.at(30, 20, 0), 255);
  EXPECT_EQ(img.at(30, 20, 2), 255);
}

TEST(MappingRender, WritesPngAndRejectsBadOptions) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sensornet_render_" + std::to_string(::getpid()) + "_" +
                    std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  std::filesystem::create_directories(dir);
  render_map_png(sample_grid(), dir / "map.png", {});
  std::ifstream in(dir / "map.png", std::ios::binary);
  std::string magic(8, '\0');
  in.read(magic.data(), 8);
  EXPECT_EQ(magic, std::string("\x89PNG\r\n\x1a\n", 8));
  std::filesystem::remove_all(dir);
  RenderOptions bad;
  bad.pixels_per_cell = 0;
  EXPECT_THROW(render_map(sample_grid(), bad), std::invalid_argument);
  EXPECT_THROW(write_png(render_map(sample_grid()), "/nonexistent_dir_sensornet/x.png"),
               std::runtime_error);
}

}  // namespace
}  // namespace sensornet::mapping

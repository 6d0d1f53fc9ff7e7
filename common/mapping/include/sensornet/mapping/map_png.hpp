#pragma once
// OpenCV's image codecs for map_io (sensornet_mapio): maps as PNG, and map_server worlds in
// any format OpenCV decodes. The sensor node does without (PGM only), so OpenCV stays off a
// Pi's link line.
//
//   mapping::save_map(grid, "map.yaml", {mapping::MapImageFormat::kPng, &opencv_image_codec()});
//   const auto world = mapping::load_map("world.yaml", &opencv_image_codec());

#include "sensornet/mapping/map_io.hpp"

namespace sensornet::mapping {

const ImageCodec& opencv_image_codec();

}  // namespace sensornet::mapping

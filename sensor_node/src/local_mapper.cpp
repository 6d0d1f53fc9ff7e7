#include "sensornet/sensor_node/local_mapper.hpp"

#include <cmath>
#include <stdexcept>

namespace sensornet::sensor_node {
namespace {

mapping::GridGeometry centred_geometry(double resolution, double size) {
  const int cells = static_cast<int>(std::ceil(size / resolution));
  const double half = cells * resolution / 2.0;
  return mapping::GridGeometry(resolution, Pose2D{-half, -half, 0.0}, cells, cells);
}

}  // namespace

void LocalMapperOptions::validate() const {
  if (sensor_id.empty()) throw std::invalid_argument("local map: sensor id must not be empty");
  if (!(resolution > 0.0)) throw std::invalid_argument("map.resolution must be > 0");
  if (!(size >= resolution)) throw std::invalid_argument("map.size must be >= map.resolution");
  grid.validate();
  insert.validate();
  motion.validate();
}

LocalMapper::LocalMapper(const LocalMapperOptions& options)
    : options_((options.validate(), options)),
      grid_(centred_geometry(options.resolution, options.size), options.grid),
      detector_(options.motion),
      published_(grid_.size(), mapping::CellState::kUnknown) {}

ScanResult LocalMapper::process(const LaserScan& scan) {
  ScanResult result;
  moving_.clear();
  if (options_.motion_enabled && scans_ >= options_.motion_warmup_scans) {
    result.motion = detector_.detect(grid_, scan, options_.mounting, &moving_);
    if (result.motion) {
      ++motion_events_;
    } else {
      moving_.clear();  // too few points to be sure: map them as usual
    }
  }
  // Moving points clear the space in front of them but leave no wall behind.
  result.insert = mapping::insert_scan(grid_, scan, options_.mounting, options_.insert, moving_);
  ++scans_;
  return result;
}

OccupancyGrid LocalMapper::map_message(const Time& stamp) const {
  OccupancyGrid m = grid_.to_occupancy_grid(mapping::OccupancyExport::kProbability);
  m.header.stamp = stamp;
  m.header.frame_id = options_.sensor_id;
  m.map_id = options_.sensor_id;
  return m;
}

double LocalMapper::changed_fraction() const {
  std::size_t changed = 0;
  for (std::size_t i = 0; i < published_.size(); ++i) changed += grid_.state(i) != published_[i];
  return static_cast<double>(changed) / static_cast<double>(published_.size());
}

void LocalMapper::mark_published() {
  for (std::size_t i = 0; i < published_.size(); ++i) published_[i] = grid_.state(i);
}

}  // namespace sensornet::sensor_node

#include "sensornet/worlds/carmen_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/mapping/inverse_sensor_model.hpp"

namespace sensornet::worlds {
namespace {

std::vector<logs::ScanRecord> read_scans(const std::filesystem::path& log,
                                         const CarmenWorldOptions& options) {
  logs::ReaderOptions ro;
  ro.read_odometry = false;
  logs::CarmenReader reader(log, ro);
  std::vector<logs::ScanRecord> scans;
  while (auto rec = reader.next_scan()) {
    if (options.stop && options.stop()) throw Stopped(log.string() + ": stopped while reading");
    scans.push_back(std::move(*rec));
    if (options.progress && scans.size() % 100 == 0)
      options.progress(0.5 * reader.progress().fraction());
  }
  if (scans.empty()) throw std::runtime_error(log.string() + ": no laser scans in the log");
  return scans;
}

}  // namespace

OccupancyGrid map_carmen_log(const std::filesystem::path& log, const CarmenWorldOptions& options) {
  const auto scans = read_scans(log, options);
  // Extent: every wall point that will be inserted, plus a margin.
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = min_x;
  double max_x = -min_x;
  double max_y = -min_x;
  for (const auto& rec : scans) {
    const auto& s = rec.scan;
    for (std::size_t i = 0; i < s.ranges.size(); ++i) {
      const double r = s.ranges[i];
      if (!std::isfinite(r) || r <= 0.0 || r >= double{s.range_max} || r > options.range_cutoff) {
        continue;
      }
      const double a =
          rec.pose.theta + double{s.angle_min} + static_cast<double>(i) * double{s.angle_increment};
      const double x = rec.pose.x + r * std::cos(a);
      const double y = rec.pose.y + r * std::sin(a);
      min_x = std::min(min_x, x);
      max_x = std::max(max_x, x);
      min_y = std::min(min_y, y);
      max_y = std::max(max_y, y);
    }
  }
  if (!(min_x <= max_x)) throw std::runtime_error(log.string() + ": no usable laser returns");
  const double res = options.resolution;
  const Pose2D origin{std::floor((min_x - options.margin) / res) * res,
                      std::floor((min_y - options.margin) / res) * res, 0.0};
  const int width = static_cast<int>(std::ceil((max_x + options.margin - origin.x) / res));
  const int height = static_cast<int>(std::ceil((max_y + options.margin - origin.y) / res));
  mapping::LogOddsGrid grid(mapping::GridGeometry(res, origin, width, height), options.grid);

  mapping::ScanInsertOptions insert;
  insert.range_cutoff = options.range_cutoff;
  // No-return beams of a SICK at 80 m say little about free space near the robot.
  insert.no_return_clear_range = 0.0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    if (options.stop && options.stop()) throw Stopped(log.string() + ": stopped while mapping");
    mapping::insert_scan(grid, scans[k].scan, scans[k].pose, insert);
    if (options.progress && k % 50 == 0) {
      options.progress(0.5 + 0.5 * static_cast<double>(k) / static_cast<double>(scans.size()));
    }
  }
  OccupancyGrid map = grid.to_occupancy_grid(mapping::OccupancyExport::kTrinary);
  map.map_id = log.filename().string();
  map.header.frame_id = "world";
  if (options.progress) options.progress(1.0);
  return map;
}

std::shared_ptr<sim::World> world_from_carmen(const std::filesystem::path& log,
                                              const CarmenWorldOptions& options) {
  return std::make_shared<sim::World>(map_carmen_log(log, options));
}

}  // namespace sensornet::worlds

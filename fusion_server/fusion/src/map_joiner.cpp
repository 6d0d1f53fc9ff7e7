#include "sensornet/fusion/map_joiner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::fusion {
namespace {

void check_grid(const OccupancyGrid& g, const char* what) {
  if (!(g.resolution > 0.0) || g.width == 0 || g.height == 0 ||
      g.data.size() != static_cast<std::size_t>(g.width) * g.height) {
    throw std::invalid_argument(std::string("join_maps: ") + what +
                                " is empty or its size does not match width x height");
  }
}

// Log-odds of one source cell value, or NaN for unknown.
struct Evidence {
  double lo_min, lo_max;
  double operator()(int8_t v) const {
    if (v < 0 || v > 100) return std::nan("");
    const double p = v / 100.0;
    const double l = p <= 0.0 ? lo_min : p >= 1.0 ? lo_max : std::log(p / (1.0 - p));
    return std::clamp(l, lo_min, lo_max);
  }
};

}  // namespace

void JoinOptions::validate() const {
  auto fail = [](const char* f, const char* w) {
    throw std::invalid_argument(std::string("JoinOptions.") + f + ": " + w);
  };
  if (!(robot_weight >= 0.0)) fail("robot_weight", "must be >= 0");
  if (!(clamp_min_probability > 0.0 && clamp_min_probability < 0.5))
    fail("clamp_min_probability", "must be in (0, 0.5)");
  if (!(clamp_max_probability > 0.5 && clamp_max_probability < 1.0))
    fail("clamp_max_probability", "must be in (0.5, 1)");
  if (!(margin >= 0.0)) fail("margin", "must be >= 0");
}

OccupancyGrid join_maps(const OccupancyGrid& robot_map, const std::vector<PlacedMap>& sensors,
                        const JoinOptions& options) {
  options.validate();
  check_grid(robot_map, "the robot map");
  if (robot_map.origin.theta != 0.0) {
    throw std::invalid_argument("join_maps: the robot map must be axis-aligned (origin theta 0)");
  }
  const double res = robot_map.resolution;
  double min_x = robot_map.origin.x, min_y = robot_map.origin.y;
  double max_x = min_x + robot_map.width * res, max_y = min_y + robot_map.height * res;
  for (const PlacedMap& s : sensors) {
    if (s.map == nullptr) throw std::invalid_argument("join_maps: a sensor map is null");
    check_grid(*s.map, "a sensor map");
    const OccupancyGrid& g = *s.map;
    const double w = g.width * g.resolution, h = g.height * g.resolution;
    for (const Point2D corner : {Point2D{0, 0}, Point2D{w, 0}, Point2D{0, h}, Point2D{w, h}}) {
      const Point2D c = geometry::transform(geometry::compose(s.pose, g.origin), corner);
      min_x = std::min(min_x, c.x);
      min_y = std::min(min_y, c.y);
      max_x = std::max(max_x, c.x);
      max_y = std::max(max_y, c.y);
    }
  }
  // Keep the robot map's lattice: the global map's cells coincide with its cells.
  const double m = options.margin;
  const long x0 = static_cast<long>(std::floor((min_x - m - robot_map.origin.x) / res));
  const long y0 = static_cast<long>(std::floor((min_y - m - robot_map.origin.y) / res));
  const long x1 = static_cast<long>(std::ceil((max_x + m - robot_map.origin.x) / res));
  const long y1 = static_cast<long>(std::ceil((max_y + m - robot_map.origin.y) / res));
  const long width = x1 - x0, height = y1 - y0;

  OccupancyGrid out;
  out.map_id = options.map_id;
  out.resolution = res;
  out.width = static_cast<uint32_t>(width);
  out.height = static_cast<uint32_t>(height);
  out.origin = {robot_map.origin.x + static_cast<double>(x0) * res,
                robot_map.origin.y + static_cast<double>(y0) * res, 0.0};
  const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<float> log_odds(cells, 0.0F);
  std::vector<uint8_t> seen(cells, 0);

  const Evidence evidence{
      std::log(options.clamp_min_probability / (1 - options.clamp_min_probability)),
      std::log(options.clamp_max_probability / (1 - options.clamp_max_probability))};
  if (options.robot_weight > 0.0) {
    for (uint32_t y = 0; y < robot_map.height; ++y) {
      for (uint32_t x = 0; x < robot_map.width; ++x) {
        const double l = evidence(robot_map.data[std::size_t{y} * robot_map.width + x]);
        if (std::isnan(l)) continue;
        const std::size_t i = static_cast<std::size_t>(y - y0) * static_cast<std::size_t>(width) +
                              static_cast<std::size_t>(x - x0);
        log_odds[i] += static_cast<float>(options.robot_weight * l);
        seen[i] = 1;
      }
    }
  }

  for (const PlacedMap& s : sensors) {
    const OccupancyGrid& g = *s.map;
    // Global cell centre -> sensor grid cell: world -> sensor frame -> grid origin frame.
    const Pose2D grid_in_world = geometry::compose(s.pose, g.origin);
    const Pose2D world_in_grid = geometry::inverse(grid_in_world);
    const double w = g.width * g.resolution, h = g.height * g.resolution;
    double bx0 = 1e300, by0 = 1e300, bx1 = -1e300, by1 = -1e300;
    for (const Point2D corner : {Point2D{0, 0}, Point2D{w, 0}, Point2D{0, h}, Point2D{w, h}}) {
      const Point2D c = geometry::transform(grid_in_world, corner);
      bx0 = std::min(bx0, c.x);
      by0 = std::min(by0, c.y);
      bx1 = std::max(bx1, c.x);
      by1 = std::max(by1, c.y);
    }
    const long gx0 = std::max(0L, static_cast<long>(std::floor((bx0 - out.origin.x) / res)));
    const long gy0 = std::max(0L, static_cast<long>(std::floor((by0 - out.origin.y) / res)));
    const long gx1 = std::min(width, static_cast<long>(std::ceil((bx1 - out.origin.x) / res)));
    const long gy1 = std::min(height, static_cast<long>(std::ceil((by1 - out.origin.y) / res)));
    const double inv = 1.0 / g.resolution;
    for (long gy = gy0; gy < gy1; ++gy) {
      for (long gx = gx0; gx < gx1; ++gx) {
        const Point2D centre{out.origin.x + (static_cast<double>(gx) + 0.5) * res,
                             out.origin.y + (static_cast<double>(gy) + 0.5) * res};
        const Point2D local = geometry::transform(world_in_grid, centre);
        const long sx = static_cast<long>(std::floor(local.x * inv));
        const long sy = static_cast<long>(std::floor(local.y * inv));
        if (sx < 0 || sy < 0 || sx >= static_cast<long>(g.width) ||
            sy >= static_cast<long>(g.height))
          continue;
        const double l =
            evidence(g.data[static_cast<std::size_t>(sy) * g.width + static_cast<std::size_t>(sx)]);
        if (std::isnan(l)) continue;
        const std::size_t i = static_cast<std::size_t>(gy) * static_cast<std::size_t>(width) +
                              static_cast<std::size_t>(gx);
        log_odds[i] += static_cast<float>(s.weight * l);
        seen[i] = 1;
      }
    }
  }

  out.data.assign(cells, OccupancyGrid::kUnknown);
  for (std::size_t i = 0; i < cells; ++i) {
    if (!seen[i]) continue;
    const double p = 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds[i])));
    out.data[i] = static_cast<int8_t>(std::lround(100.0 * p));
  }
  return out;
}

OccupancyGrid join_submaps(const std::vector<PlacedMap>& submaps, double resolution,
                           const JoinOptions& options) {
  if (submaps.empty()) throw std::invalid_argument("join_submaps: no submap");
  if (!(resolution > 0.0)) throw std::invalid_argument("join_submaps: resolution must be > 0");
  if (submaps.front().map == nullptr) throw std::invalid_argument("join_submaps: a submap is null");
  // One unknown cell on the world-anchored lattice, where the first submap's frame is:
  // join_maps grows the grid over every submap and takes nothing from this cell.
  const Pose2D first = geometry::compose(submaps.front().pose, submaps.front().map->origin);
  OccupancyGrid base;
  base.resolution = resolution;
  base.width = base.height = 1;
  base.origin = {std::floor(first.x / resolution) * resolution,
                 std::floor(first.y / resolution) * resolution, 0.0};
  base.data.assign(1, OccupancyGrid::kUnknown);
  JoinOptions o = options;
  o.robot_weight = 0.0;
  return join_maps(base, submaps, o);
}

}  // namespace sensornet::fusion

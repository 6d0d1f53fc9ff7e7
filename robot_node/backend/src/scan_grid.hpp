#pragma once
// Scans as the back end uses them: the returns to match (robot frame, cut to max_range),
// their spread (for the information model) and ray insertion into a log-odds grid at a
// pose, for the submaps and the final map (hits before misses, each cell once per scan:
// the rule of mapping::insert_scan and Cartographer's range data inserter, Hess 2016).

#include <vector>

#include "sensornet/backend/submap_backend.hpp"
#include "sensornet/mapping/log_odds_grid.hpp"

namespace sensornet::backend {

// The returns that ended on an obstacle within max_range of the lidar, robot frame.
std::vector<Point2D> hit_points(const FrontEndScan& scan, double max_range);

// Root mean square distance of points from the robot origin (the lever arm that turns a
// translation sigma into a heading sigma); 1 for no points.
double rms_range(const std::vector<Point2D>& points);

// Axis-aligned box (world frame) holding every ray of the scans at their poses.
struct Box {
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  void add(const Point2D& p);
  bool empty() const { return min_x > max_x; }
};
void add_rays(Box& box, const FrontEndScan& scan, const Pose2D& pose, double max_range);

// A grid of `resolution` cells covering the box with one cell of margin.
mapping::GridGeometry geometry_for(const Box& box, double resolution);
// The grid the whole map is rendered in: geometry_for(box)'s cells, widened to whole blocks
// of `block` cells on the resolution lattice. It changes only when the box crosses a block's
// edge, so a kept rendering can take the next scans in the same grid (the same cell edges,
// the same rounding) instead of being rendered again whenever the box grows a cell.
mapping::GridGeometry block_geometry_for(const Box& box, double resolution, int block);
// `grid` cut to `tight`, a geometry on the same lattice inside it (geometry_for's inside
// block_geometry_for's): the cells themselves, nothing rendered again.
OccupancyGrid crop(const OccupancyGrid& grid, const mapping::GridGeometry& tight);

// Inserts the scan's rays with the robot at `pose` (grid's world frame). Rays longer than
// max_range are cut there and mark no hit.
void insert_rays(mapping::LogOddsGrid& grid, const FrontEndScan& scan, const Pose2D& pose,
                 double max_range);

}  // namespace sensornet::backend

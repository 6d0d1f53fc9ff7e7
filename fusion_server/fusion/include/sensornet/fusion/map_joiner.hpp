#pragma once
// The global map: the robot's map joined with every placed sensor map, fused in log-odds.
//
// Cells are independent binary variables (Moravec & Elfes 1985), so evidence from maps
// built from independent scans adds in log-odds: l = sum_k w_k logit(p_k). Each source's
// probability is clamped first (a map that says "certainly free" must not veto a wall
// another source saw). A global cell takes its value from each source's cell under its
// centre (nearest cell: the sensor maps are resampled, never splatted, so a rotated
// sensor map leaves no holes). Cells no source observed stay unknown.
//
// The output is axis-aligned in the world frame, at the robot map's resolution, and
// covers the robot map plus every placed sensor map.

#include <string>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/occupancy_grid.hpp"

namespace sensornet::fusion {

struct PlacedMap {
  const OccupancyGrid* map = nullptr;  // in its own frame (ROS layout)
  Pose2D pose;                         // its frame's pose in the world
  double weight = 1.0;
};

struct JoinOptions {
  double robot_weight = 1.0;
  double clamp_min_probability = 0.12;  // each source's p is clamped to [min, max]
  double clamp_max_probability = 0.97;
  double margin = 0.0;  // m of unknown added around the union of the sources
  std::string map_id = "global";
  void validate() const;
};

// Throws std::invalid_argument for an empty or inconsistent robot map.
OccupancyGrid join_maps(const OccupancyGrid& robot_map, const std::vector<PlacedMap>& sensors,
                        const JoinOptions& options = {});

// The robot's map made of its submaps at their poses (the optimised graph's), the same way:
// each one's evidence resampled into one axis-aligned grid of `resolution` anchored on the
// world origin, and added with its weight (the back end puts every scan into two submaps:
// 0.5 counts each scan once). Throws std::invalid_argument for no submap or a bad one.
OccupancyGrid join_submaps(const std::vector<PlacedMap>& submaps, double resolution,
                           const JoinOptions& options = {});

}  // namespace sensornet::fusion

#pragma once
// Inverse sensor model for a 2-D scanning range finder: turns one LaserScan taken at a
// known pose into log-odds evidence (Thrun, Burgard, Fox, "Probabilistic Robotics", 2005,
// sec. 9.2, the "inverse_range_sensor_model" with the beam width reduced to a ray).
//
// Each beam i points at angle_min + i * angle_increment in the sensor frame. The cells the
// ray crosses before the return (exact traversal, ray_traversal.hpp) get a miss
// (p_miss), the cell the ray ends in gets a hit (p_hit).
//
// Beams without a usable return carry information too (the sensor saw nothing up to some
// distance), but less: they clear free space up to min(range_cutoff, no_return_clear_range)
// and mark nothing occupied. A beam counts as
//  * no-return: range >= range_max (when the scan sets range_max > 0), range >=
//    range_cutoff, or +inf;
//  * invalid: NaN, -inf, <= 0, or < range_min (the URG-04LX reports its error codes as
//    ranges below 20 mm). Invalid beams clear like no-returns unless clear_invalid_beams
//    is false. Neither kind can write outside the grid: every cell is bounds-checked and
//    non-finite geometry yields no cells.
//
// Each cell is updated at most once per scan (once_per_scan, the default): with 683 beams
// fanning out of one cell, the cells next to the sensor would otherwise receive hundreds
// of misses per scan and the scan would count as hundreds of independent observations.
// Hits are applied first, so a wall cell hit by one beam is not cleared in the same scan
// by a neighbouring beam that grazes it (the same rule as Cartographer's
// ProbabilityGridRangeDataInserter2D, W. Hess et al., ICRA 2016). With once_per_scan off,
// each beam still updates each of its cells at most once and never counts its hit cell as
// free.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sensornet/mapping/log_odds_grid.hpp"
#include "sensornet/messages/common.hpp"
#include "sensornet/messages/laser_scan.hpp"

namespace sensornet::mapping {

struct ScanInsertOptions {
  // Returns at or beyond this are treated as no-return (m). 5 m: the URG-04LX is specified
  // to 5.6 m but its +-3 % error makes the last metre more misleading than useful at 5 cm.
  double range_cutoff = 5.0;
  // How far a no-return beam clears (m), further capped by range_cutoff. 4 m: the
  // URG-04LX's guaranteed detection range (up to 4.095 m on white paper); beyond it a
  // missing echo may be a dark surface rather than free space.
  double no_return_clear_range = 4.0;
  // Clear along invalid beams (NaN, <= 0, < range_min) like along no-return beams.
  bool clear_invalid_beams = true;
  // Update each cell at most once per scan (hits first); see above.
  bool once_per_scan = true;

  // Throws std::invalid_argument naming the field: range_cutoff must be finite and > 0,
  // no_return_clear_range finite and >= 0.
  void validate() const;
};

struct ScanInsertStats {
  std::size_t beams_used = 0;       // beams with a valid return (one hit each, in or out of grid)
  std::size_t no_return_beams = 0;  // beams beyond range / cutoff
  std::size_t invalid_beams = 0;    // NaN, -inf, <= 0, < range_min
  std::size_t cells_updated = 0;    // cell updates applied (hits + misses, inside the grid)
  bool operator==(const ScanInsertStats&) const = default;
};

// Inserts one scan taken with the sensor at `sensor_pose_in_map` (the map frame is the
// grid's world frame). Throws std::invalid_argument for a non-finite pose, a non-finite
// angle_min / angle_increment or invalid options.
ScanInsertStats insert_scan(LogOddsGrid& grid, const LaserScan& scan,
                            const Pose2D& sensor_pose_in_map,
                            const ScanInsertOptions& options = {});

// As above, but beams flagged in `free_only` (index = beam, non-zero = flagged; may be
// shorter than the scan) clear the cells up to their return and mark no hit: a moving
// object's points say the space in front of it is free, not that a wall stands there.
ScanInsertStats insert_scan(LogOddsGrid& grid, const LaserScan& scan,
                            const Pose2D& sensor_pose_in_map, const ScanInsertOptions& options,
                            const std::vector<uint8_t>& free_only);

}  // namespace sensornet::mapping

#pragma once
// LogOddsGrid: an occupancy grid that accumulates evidence as clamped log-odds.
//
// Occupancy grids: H. Moravec and A. Elfes, "High Resolution Maps from Wide Angle Sonar",
// ICRA 1985; A. Elfes, "Using Occupancy Grids for Mobile Robot Perception and Navigation",
// IEEE Computer 22(6), 1989. With independent cells the Bayes update is a sum in log-odds
// l = ln(p / (1 - p)): l += logit(p_hit) for a hit, l += logit(p_miss) for a pass-through
// (Thrun, Burgard, Fox, "Probabilistic Robotics", 2005, table 9.1).
//
// Clamping (OctoMap: A. Hornung et al., "OctoMap: an efficient probabilistic 3D mapping
// framework based on octrees", Autonomous Robots 34(3), 2013) bounds how confident a cell
// can get, so a door that opens or a person who walks away is re-learned after a handful
// of scans instead of after as many scans as it was observed.
//
// Representation: int16 fixed point, kUnitsPerLogOdds units per nat (resolution 0.001,
// range +-32), updated with a saturating add. Against float log-odds this halves the
// value memory and the clamp is an integer min/max with no exp/log in the update; against
// Cartographer's uint16 probability tables (W. Hess et al., "Real-Time Loop Closure in 2D
// LIDAR SLAM", ICRA 2016) it needs no 64 KiB lookup table per update kind and the update
// stays a plain add. bench/mapping measures the whole scan insertion against a float
// step-sampling baseline and against the same traversal with float cells.
//
// Next to the log-odds each cell has a 16-bit update stamp: 0 means never observed, any
// other value is the scan that last touched it. That one array gives the "observed" flag
// (needed to tell "unknown" from "p = 0.5") and lets a scan update each cell at most once
// (see inverse_sensor_model.hpp). 4 bytes per cell in all, the same as bare float
// log-odds. The stamp wraps every 65534 scans (1.8 h at 10 Hz); begin_scan() then resets
// the stamps in one pass over the grid (~1 ms for a 400 x 400 map), keeping "observed".
//
// Measured (bench/mapping, local 208 x 208 map, 683-beam scan, x86, one core): int16 +
// 16-bit stamps ~150 us per scan against ~170 us for the same traversal on float cells,
// a modest gain (the local map fits in cache either way); the rest of the case is memory
// (global maps on the Pi) and exactness: integer saturation gives bit-identical maps from
// the same scans on the ARM nodes and on the x86 server.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sensornet/mapping/grid_geometry.hpp"
#include "sensornet/messages/occupancy_grid.hpp"

namespace sensornet::mapping {

// Defaults for a Hokuyo URG-04LX on 50 mm cells. Its range error is +-30 mm below 1 m and
// +-3 % beyond (up to +-120 mm = 2.4 cells at 4 m), so a single return is only moderately
// trustworthy about which cell it hit: p_hit 0.7 / p_miss 0.4 and clamps 0.12 / 0.97 are
// OctoMap's defaults for range sensors of that class. A saturated occupied cell (0.97)
// falls below 0.5 after 9 misses, a saturated free cell (0.12) becomes occupied after 3
// hits. The thresholds are ROS map_server's occupied_thresh / free_thresh.
struct LogOddsOptions {
  double p_hit = 0.7;                   // P(occupied | beam ended in the cell), (0.5, 1)
  double p_miss = 0.4;                  // P(occupied | beam passed through), (0, 0.5)
  double clamp_min_probability = 0.12;  // lower clamp, (0, 0.5)
  double clamp_max_probability = 0.97;  // upper clamp, (0.5, 1)
  double occupied_threshold = 0.65;     // p >= this: occupied
  double free_threshold = 0.196;        // p <= this: free

  // Throws std::invalid_argument naming the first bad field and its value: probabilities
  // outside their interval (or NaN), an update too small for the fixed-point resolution,
  // a clamp beyond the int16 range (|logit| > 31), thresholds not ordered
  // clamp_min <= free_threshold < occupied_threshold <= clamp_max.
  void validate() const;
};

enum class CellState : uint8_t {
  kUnknown,    // never observed
  kFree,       // p <= free_threshold
  kOccupied,   // p >= occupied_threshold
  kUncertain,  // observed, between the thresholds
};

enum class OccupancyExport : uint8_t {
  kProbability,  // observed cells: round(100 * p), never observed: -1
  kTrinary,      // free 0, occupied 100, uncertain or never observed: -1
};

double log_odds_from_probability(double p);
double probability_from_log_odds(double l);

class LogOddsGrid {
 public:
  using Value = int16_t;
  using Stamp = uint16_t;  // 0: never observed; otherwise the scan that last updated it
  static constexpr double kUnitsPerLogOdds = 1024.0;

  // Throws std::invalid_argument if options.validate() does (or the geometry is empty).
  explicit LogOddsGrid(const GridGeometry& geometry, const LogOddsOptions& options = {});

  // ROS layout in, see OccupancyGrid: -1 -> never observed, v in 0..100 -> observed with
  // p = v / 100 clamped to [clamp_min, clamp_max] (so 0 reads back as 12 with the default
  // clamps). Throws std::invalid_argument for a bad resolution/size or a value outside
  // -1..100 (naming the cell).
  static LogOddsGrid from_occupancy_grid(const OccupancyGrid& grid,
                                         const LogOddsOptions& options = {});
  // header and map_id are left empty for the caller.
  OccupancyGrid to_occupancy_grid(OccupancyExport mode = OccupancyExport::kProbability) const;

  const GridGeometry& geometry() const { return geometry_; }
  const LogOddsOptions& options() const { return options_; }

  // Fixed-point constants derived from the options.
  Value hit_delta() const { return hit_delta_; }
  Value miss_delta() const { return miss_delta_; }
  Value min_value() const { return min_value_; }
  Value max_value() const { return max_value_; }
  static Value to_fixed(double log_odds);  // rounds, saturates to int16
  static double to_log_odds(Value v) { return v / kUnitsPerLogOdds; }

  // Per-cell queries; precondition geometry().contains(c) / i < size().
  Value raw(std::size_t i) const { return values_[i]; }
  double log_odds(const CellIndex& c) const { return to_log_odds(values_[geometry_.index(c)]); }
  double probability(const CellIndex& c) const;
  bool observed(const CellIndex& c) const { return stamps_[geometry_.index(c)] != 0; }
  bool observed(std::size_t i) const { return stamps_[i] != 0; }
  Stamp last_update(std::size_t i) const { return stamps_[i]; }
  CellState state(const CellIndex& c) const { return state(geometry_.index(c)); }
  CellState state(std::size_t i) const;
  std::size_t observed_count() const;
  std::size_t size() const { return values_.size(); }

  // Evidence outside a scan (each marks the cell observed). Precondition contains(c).
  void update_hit(const CellIndex& c) { apply(geometry_.index(c), hit_delta_, kNoScan); }
  void update_miss(const CellIndex& c) { apply(geometry_.index(c), miss_delta_, kNoScan); }
  // Sets the cell to a probability (clamped), marking it observed.
  void set_probability(const CellIndex& c, double p);
  // Back to never observed / p = 0.5 everywhere.
  void reset();

  // Scan bookkeeping for "each cell at most once per scan": begin_scan() returns a fresh
  // stamp; apply_once() applies delta and returns true unless the cell already carries
  // that stamp.
  Stamp begin_scan();
  bool apply_once(std::size_t i, Value delta, Stamp scan) {
    if (stamps_[i] == scan) return false;
    apply(i, delta, scan);
    return true;
  }
  // Unconditional saturating update, stamping the cell with `scan` (kNoScan outside scans).
  void apply(std::size_t i, Value delta, Stamp scan) {
    int v = values_[i] + delta;
    v = v < min_value_ ? min_value_ : v;
    v = v > max_value_ ? max_value_ : v;
    values_[i] = static_cast<Value>(v);
    stamps_[i] = scan;
  }
  static constexpr Stamp kNoScan = 1;  // "observed, not by a numbered scan"

 private:
  GridGeometry geometry_;
  LogOddsOptions options_;
  Value hit_delta_ = 0;
  Value miss_delta_ = 0;
  Value min_value_ = 0;
  Value max_value_ = 0;
  Value free_value_ = 0;      // cells <= this are free
  Value occupied_value_ = 0;  // cells >= this are occupied
  Stamp scan_ = kNoScan;
  std::vector<Value> values_;
  std::vector<Stamp> stamps_;
};

}  // namespace sensornet::mapping

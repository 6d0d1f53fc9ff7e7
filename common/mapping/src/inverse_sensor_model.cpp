#include "sensornet/mapping/inverse_sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "sensornet/mapping/ray_traversal.hpp"

namespace sensornet::mapping {
namespace {

enum class BeamKind : unsigned char { kHit, kNoReturn, kInvalid };

struct Beam {
  Point2D end;  // grid units
  bool has_hit;
};

BeamKind classify(float range, double range_min, double range_max, double cutoff) {
  if (std::isnan(range) || range == -HUGE_VALF || range <= 0.0F) return BeamKind::kInvalid;
  const double r = range;
  if (std::isfinite(range_min) && r < range_min) return BeamKind::kInvalid;
  if (range == HUGE_VALF || r >= cutoff) return BeamKind::kNoReturn;
  if (range_max > 0.0 && r >= range_max) return BeamKind::kNoReturn;  // NaN range_max: unset
  return BeamKind::kHit;
}

// Calls update(index) for every in-grid cell the beam clears: all its cells, except the
// last one when the beam ended in a hit.
template <typename Update>
void walk_free_cells(const GridGeometry& geo, const Point2D& start, const Beam& beam,
                     Update&& update) {
  SegmentTraversal t(start, beam.end);
  if (!t.valid()) return;
  // Traversal cells stay inside the bounding box of the first and last cell, so when both
  // are in the (rectangular) grid no per-cell bounds check is needed: the common case for a
  // local map sized to the range cutoff.
  if (geo.contains(t.cell()) && geo.contains(t.last_cell())) {
    while (!t.at_end()) {
      update(geo.index(t.cell()));
      t.advance();
    }
    if (!beam.has_hit) update(geo.index(t.cell()));
    return;
  }
  while (!t.at_end()) {
    if (geo.contains(t.cell())) update(geo.index(t.cell()));
    t.advance();
  }
  if (!beam.has_hit && geo.contains(t.cell())) update(geo.index(t.cell()));
}

}  // namespace

void ScanInsertOptions::validate() const {
  auto fail = [](const char* field, double value, const char* what) {
    std::ostringstream os;
    os.precision(10);
    os << "ScanInsertOptions." << field << " = " << value << ": " << what;
    throw std::invalid_argument(os.str());
  };
  if (!(std::isfinite(range_cutoff) && range_cutoff > 0.0)) {
    fail("range_cutoff", range_cutoff, "must be finite and > 0");
  }
  if (!(std::isfinite(no_return_clear_range) && no_return_clear_range >= 0.0)) {
    fail("no_return_clear_range", no_return_clear_range, "must be finite and >= 0");
  }
}

ScanInsertStats insert_scan(LogOddsGrid& grid, const LaserScan& scan,
                            const Pose2D& sensor_pose_in_map, const ScanInsertOptions& options) {
  static const std::vector<uint8_t> kNone;
  return insert_scan(grid, scan, sensor_pose_in_map, options, kNone);
}

ScanInsertStats insert_scan(LogOddsGrid& grid, const LaserScan& scan,
                            const Pose2D& sensor_pose_in_map, const ScanInsertOptions& options,
                            const std::vector<uint8_t>& free_only) {
  options.validate();
  if (!(std::isfinite(sensor_pose_in_map.x) && std::isfinite(sensor_pose_in_map.y) &&
        std::isfinite(sensor_pose_in_map.theta))) {
    throw std::invalid_argument("insert_scan: sensor pose is not finite");
  }
  if (!(std::isfinite(scan.angle_min) && std::isfinite(scan.angle_increment))) {
    throw std::invalid_argument("insert_scan: scan angle_min / angle_increment not finite");
  }
  const GridGeometry& geo = grid.geometry();
  const Point2D start = geo.world_to_grid({sensor_pose_in_map.x, sensor_pose_in_map.y});
  const double cells_per_metre = 1.0 / geo.resolution();
  const double clear_range = std::min(options.range_cutoff, options.no_return_clear_range);

  ScanInsertStats stats;
  const std::size_t n = scan.ranges.size();
  thread_local std::vector<Beam> beams;  // scratch, reused across scans
  beams.clear();
  beams.reserve(n);

  // Beam directions in grid axes by rotating a unit vector by angle_increment per beam
  // (one sincos per scan instead of per beam; the drift over 1000 beams is ~1e-13 rad).
  const double first = sensor_pose_in_map.theta - geo.origin().theta + double{scan.angle_min};
  const double inc = scan.angle_increment;
  double c = std::cos(first);
  double s = std::sin(first);
  const double ci = std::cos(inc);
  const double si = std::sin(inc);
  for (std::size_t i = 0; i < n; ++i) {
    const double dir_x = c;
    const double dir_y = s;
    c = dir_x * ci - dir_y * si;
    s = dir_y * ci + dir_x * si;
    const BeamKind kind = classify(scan.ranges[i], double{scan.range_min}, double{scan.range_max},
                                   options.range_cutoff);
    double length = 0.0;  // metres
    if (kind == BeamKind::kHit) {
      ++stats.beams_used;
      length = double{scan.ranges[i]};
    } else {
      ++(kind == BeamKind::kNoReturn ? stats.no_return_beams : stats.invalid_beams);
      if (kind == BeamKind::kInvalid && !options.clear_invalid_beams) continue;
      if (clear_range <= 0.0) continue;
      length = clear_range;
    }
    const double cells = length * cells_per_metre;
    const bool hit = kind == BeamKind::kHit && !(i < free_only.size() && free_only[i] != 0);
    beams.push_back({{start.x + dir_x * cells, start.y + dir_y * cells}, hit});
  }

  const LogOddsGrid::Value hit = grid.hit_delta();
  const LogOddsGrid::Value miss = grid.miss_delta();
  std::size_t updated = 0;
  if (options.once_per_scan) {
    const LogOddsGrid::Stamp stamp = grid.begin_scan();
    // Hits first: a cell that is some beam's return is not cleared in the same scan.
    for (const Beam& b : beams) {
      if (!b.has_hit) continue;
      const SegmentTraversal t(start, b.end);
      if (t.valid() && geo.contains(t.last_cell())) {
        updated += grid.apply_once(geo.index(t.last_cell()), hit, stamp) ? 1U : 0U;
      }
    }
    for (const Beam& b : beams) {
      walk_free_cells(geo, start, b,
                      [&](std::size_t i) { updated += grid.apply_once(i, miss, stamp) ? 1U : 0U; });
    }
  } else {
    for (const Beam& b : beams) {
      walk_free_cells(geo, start, b, [&](std::size_t i) {
        grid.apply(i, miss, LogOddsGrid::kNoScan);
        ++updated;
      });
      const SegmentTraversal t(start, b.end);
      if (b.has_hit && t.valid() && geo.contains(t.last_cell())) {
        grid.apply(geo.index(t.last_cell()), hit, LogOddsGrid::kNoScan);
        ++updated;
      }
    }
  }
  stats.cells_updated = updated;
  return stats;
}

}  // namespace sensornet::mapping

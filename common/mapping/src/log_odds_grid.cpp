#include "sensornet/mapping/log_odds_grid.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sensornet::mapping {
namespace {

// Shortest round-trip text, so the message shows the value as the user wrote it.
std::string shortest(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return {buf.data(), res.ptr};
}

[[noreturn]] void bad_field(const char* field, double value, const char* requirement) {
  throw std::invalid_argument(std::string("LogOddsOptions.") + field + " = " + shortest(value) +
                              ": " + requirement);
}

// Largest |log-odds| representable with headroom for one update in int32 arithmetic.
constexpr double kMaxAbsLogOdds = 31.0;

}  // namespace

double log_odds_from_probability(double p) { return std::log(p / (1.0 - p)); }
double probability_from_log_odds(double l) { return 1.0 / (1.0 + std::exp(-l)); }

void LogOddsOptions::validate() const {
  if (!(p_hit > 0.5 && p_hit < 1.0)) bad_field("p_hit", p_hit, "must be in (0.5, 1)");
  if (!(p_miss > 0.0 && p_miss < 0.5)) bad_field("p_miss", p_miss, "must be in (0, 0.5)");
  if (!(clamp_min_probability > 0.0 && clamp_min_probability < 0.5)) {
    bad_field("clamp_min_probability", clamp_min_probability, "must be in (0, 0.5)");
  }
  if (!(clamp_max_probability > 0.5 && clamp_max_probability < 1.0)) {
    bad_field("clamp_max_probability", clamp_max_probability, "must be in (0.5, 1)");
  }
  if (std::abs(log_odds_from_probability(clamp_min_probability)) > kMaxAbsLogOdds) {
    bad_field("clamp_min_probability", clamp_min_probability,
              "too close to 0 for the int16 fixed-point range (|logit| <= 31)");
  }
  if (std::abs(log_odds_from_probability(clamp_max_probability)) > kMaxAbsLogOdds) {
    bad_field("clamp_max_probability", clamp_max_probability,
              "too close to 1 for the int16 fixed-point range (|logit| <= 31)");
  }
  if (LogOddsGrid::to_fixed(log_odds_from_probability(p_hit)) < 1) {
    bad_field("p_hit", p_hit, "too close to 0.5: the update rounds to 0 in fixed point");
  }
  if (LogOddsGrid::to_fixed(log_odds_from_probability(p_miss)) > -1) {
    bad_field("p_miss", p_miss, "too close to 0.5: the update rounds to 0 in fixed point");
  }
  if (!(free_threshold >= clamp_min_probability && free_threshold < 0.5)) {
    bad_field("free_threshold", free_threshold, "must be in [clamp_min_probability, 0.5)");
  }
  if (!(occupied_threshold > 0.5 && occupied_threshold <= clamp_max_probability)) {
    bad_field("occupied_threshold", occupied_threshold, "must be in (0.5, clamp_max_probability]");
  }
}

LogOddsGrid::Value LogOddsGrid::to_fixed(double log_odds) {
  const double scaled = std::round(log_odds * kUnitsPerLogOdds);
  constexpr double kLo = std::numeric_limits<Value>::min();
  constexpr double kHi = std::numeric_limits<Value>::max();
  if (!(scaled > kLo)) return std::isnan(scaled) ? Value{0} : std::numeric_limits<Value>::min();
  if (scaled >= kHi) return std::numeric_limits<Value>::max();
  return static_cast<Value>(scaled);
}

LogOddsGrid::LogOddsGrid(const GridGeometry& geometry, const LogOddsOptions& options)
    : geometry_(geometry), options_(options) {
  options_.validate();
  if (geometry_.size() == 0) throw std::invalid_argument("LogOddsGrid: empty geometry");
  hit_delta_ = to_fixed(log_odds_from_probability(options_.p_hit));
  miss_delta_ = to_fixed(log_odds_from_probability(options_.p_miss));
  min_value_ = to_fixed(log_odds_from_probability(options_.clamp_min_probability));
  max_value_ = to_fixed(log_odds_from_probability(options_.clamp_max_probability));
  // p <= t  <=>  v <= floor(logit(t) * scale);  p >= t  <=>  v >= ceil(logit(t) * scale)
  free_value_ = static_cast<Value>(
      std::floor(log_odds_from_probability(options_.free_threshold) * kUnitsPerLogOdds));
  occupied_value_ = static_cast<Value>(
      std::ceil(log_odds_from_probability(options_.occupied_threshold) * kUnitsPerLogOdds));
  free_value_ = std::max(free_value_, min_value_);  // thresholds equal to a clamp stay reachable
  occupied_value_ = std::min(occupied_value_, max_value_);
  values_.assign(geometry_.size(), Value{0});
  stamps_.assign(geometry_.size(), Stamp{0});
}

double LogOddsGrid::probability(const CellIndex& c) const {
  return probability_from_log_odds(log_odds(c));
}

CellState LogOddsGrid::state(std::size_t i) const {
  if (stamps_[i] == 0) return CellState::kUnknown;
  if (values_[i] <= free_value_) return CellState::kFree;
  if (values_[i] >= occupied_value_) return CellState::kOccupied;
  return CellState::kUncertain;
}

std::size_t LogOddsGrid::observed_count() const {
  return static_cast<std::size_t>(
      std::count_if(stamps_.begin(), stamps_.end(), [](Stamp s) { return s != 0; }));
}

void LogOddsGrid::set_probability(const CellIndex& c, double p) {
  const std::size_t i = geometry_.index(c);
  if (std::isnan(p)) p = 0.5;
  p = std::clamp(p, options_.clamp_min_probability, options_.clamp_max_probability);
  values_[i] = std::clamp(to_fixed(log_odds_from_probability(p)), min_value_, max_value_);
  stamps_[i] = kNoScan;
}

void LogOddsGrid::reset() {
  std::fill(values_.begin(), values_.end(), Value{0});
  std::fill(stamps_.begin(), stamps_.end(), Stamp{0});
  scan_ = kNoScan;
}

LogOddsGrid::Stamp LogOddsGrid::begin_scan() {
  if (scan_ == std::numeric_limits<Stamp>::max()) {
    // Out of stamps: keep "observed", forget which scan it was.
    for (Stamp& s : stamps_) s = s != 0 ? kNoScan : Stamp{0};
    scan_ = kNoScan;
  }
  return ++scan_;
}

LogOddsGrid LogOddsGrid::from_occupancy_grid(const OccupancyGrid& grid,
                                             const LogOddsOptions& options) {
  if (grid.width > static_cast<uint32_t>(GridGeometry::kMaxCells) ||
      grid.height > static_cast<uint32_t>(GridGeometry::kMaxCells)) {
    throw std::invalid_argument("OccupancyGrid: " + std::to_string(grid.width) + "x" +
                                std::to_string(grid.height) + " cells is too large");
  }
  const GridGeometry geometry(grid.resolution, grid.origin, static_cast<int>(grid.width),
                              static_cast<int>(grid.height));
  if (grid.data.size() != geometry.size()) {
    throw std::invalid_argument("OccupancyGrid: data has " + std::to_string(grid.data.size()) +
                                " cells, width*height = " + std::to_string(geometry.size()));
  }
  LogOddsGrid out(geometry, options);
  for (std::size_t i = 0; i < grid.data.size(); ++i) {
    const int v = grid.data[i];
    if (v == OccupancyGrid::kUnknown) continue;
    if (v < 0 || v > 100) {
      const CellIndex c = geometry.cell(i);
      throw std::invalid_argument("OccupancyGrid: cell (" + std::to_string(c.x) + ", " +
                                  std::to_string(c.y) + ") has value " + std::to_string(v) +
                                  ", expected -1..100");
    }
    out.set_probability(geometry.cell(i), v / 100.0);
  }
  return out;
}

OccupancyGrid LogOddsGrid::to_occupancy_grid(OccupancyExport mode) const {
  OccupancyGrid out;
  out.resolution = geometry_.resolution();
  out.width = static_cast<uint32_t>(geometry_.width());
  out.height = static_cast<uint32_t>(geometry_.height());
  out.origin = geometry_.origin();
  out.data.resize(values_.size());
  // Table over the clamped value range: one exp per distinct value, not per cell.
  std::vector<int8_t> table(static_cast<std::size_t>(max_value_ - min_value_ + 1));
  for (int v = min_value_; v <= max_value_; ++v) {
    int8_t out_value = 0;
    if (mode == OccupancyExport::kProbability) {
      out_value =
          static_cast<int8_t>(std::lround(100.0 * probability_from_log_odds(v / kUnitsPerLogOdds)));
    } else {
      out_value = v <= free_value_       ? OccupancyGrid::kFree
                  : v >= occupied_value_ ? OccupancyGrid::kOccupied
                                         : OccupancyGrid::kUnknown;
    }
    table[static_cast<std::size_t>(v - min_value_)] = out_value;
  }
  for (std::size_t i = 0; i < values_.size(); ++i) {
    out.data[i] = stamps_[i] == 0 ? OccupancyGrid::kUnknown
                                  : table[static_cast<std::size_t>(values_[i] - min_value_)];
  }
  return out;
}

}  // namespace sensornet::mapping

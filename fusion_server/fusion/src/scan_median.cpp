#include "sensornet/fusion/scan_median.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sensornet::fusion {

void ScanMedianOptions::validate() const {
  if (window < 1) throw std::invalid_argument("ScanMedianOptions.window: must be >= 1");
  if (!(min_interval >= 0.0))
    throw std::invalid_argument("ScanMedianOptions.min_interval: must be >= 0");
  if (!(range_cutoff > 0.0))
    throw std::invalid_argument("ScanMedianOptions.range_cutoff: must be > 0");
  if (!(min_valid > 0.0 && min_valid <= 1.0))
    throw std::invalid_argument("ScanMedianOptions.min_valid: must be in (0, 1]");
}

ScanMedian::ScanMedian(const ScanMedianOptions& options)
    : options_(options), capacity_(2 * options.window) {
  options_.validate();
}

void ScanMedian::reset() {
  beams_ = 0;
  ranges_.clear();
  stamps_.clear();
  next_ = count_ = 0;
  last_stamp_ = -1e300;
}

void ScanMedian::add(const LaserScan& scan) {
  if (scan.ranges.empty()) return;
  const double t = scan.header.stamp.seconds();
  if (scan.ranges.size() != beams_ || scan.angle_min != angle_min_ ||
      scan.angle_increment != angle_increment_) {
    reset();
    beams_ = scan.ranges.size();
    angle_min_ = scan.angle_min;
    angle_increment_ = scan.angle_increment;
    ranges_.assign(capacity_ * beams_, std::numeric_limits<float>::quiet_NaN());
    stamps_.assign(capacity_, 0.0);
  } else if (t - last_stamp_ < options_.min_interval) {
    return;
  }
  last_stamp_ = t;
  stamps_[next_] = t;
  float* row = &ranges_[next_ * beams_];
  for (std::size_t i = 0; i < beams_; ++i) {
    const float r = scan.ranges[i];
    const bool valid = std::isfinite(r) && r > 0.0F && r >= scan.range_min && r < scan.range_max;
    row[i] = valid ? r : std::numeric_limits<float>::quiet_NaN();
  }
  next_ = (next_ + 1) % capacity_;
  count_ = std::min(count_ + 1, capacity_);
}

std::vector<std::size_t> ScanMedian::rows_up_to(double up_to) const {
  std::vector<std::size_t> rows;
  // Kept rows are in stamp order (add() skips a scan not min_interval after the last).
  for (std::size_t k = 1; k <= count_ && rows.size() < options_.window; ++k) {
    const std::size_t row = (next_ + capacity_ - k) % capacity_;
    if (stamps_[row] <= up_to) rows.push_back(row);
  }
  return rows;
}

std::size_t ScanMedian::scans(double up_to) const { return rows_up_to(up_to).size(); }

std::vector<Point2D> ScanMedian::points(double up_to) const {
  std::vector<Point2D> out;
  std::vector<float> v;
  const std::vector<std::size_t> rows = rows_up_to(up_to);
  const std::size_t need =
      static_cast<std::size_t>(std::ceil(options_.min_valid * static_cast<double>(rows.size())));
  for (std::size_t i = 0; i < beams_; ++i) {
    v.clear();
    for (const std::size_t k : rows) {
      const float r = ranges_[k * beams_ + i];
      if (!std::isnan(r)) v.push_back(r);
    }
    if (v.empty() || v.size() < need) continue;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    const double r = static_cast<double>(*mid);
    if (r > options_.range_cutoff) continue;
    const double a = static_cast<double>(angle_min_) +
                     static_cast<double>(i) * static_cast<double>(angle_increment_);
    out.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return out;
}

}  // namespace sensornet::fusion

#include "sensornet/logs/log_lidar_source.hpp"

#include <utility>

namespace sensornet::logs {

namespace {
ReaderOptions skipping(ReaderOptions options) {
  options.on_malformed = MalformedPolicy::kSkip;
  return options;
}
}  // namespace

LogLidarSource::LogLidarSource(std::filesystem::path path, ReaderOptions options)
    : reader_(std::move(path), skipping(std::move(options))) {
  pending_ = reader_.next_scan();
  info_.model = "carmen-log";
  info_.serial = reader_.path().string();
  if (pending_) {
    const LaserScan& s = pending_->scan;
    info_.angle_min = s.angle_min;
    info_.angle_increment = s.angle_increment;
    info_.range_min = s.range_min;
    info_.range_max = s.range_max;
    info_.scan_time = s.scan_time;
    info_.beams = static_cast<uint32_t>(s.ranges.size());
  } else {
    finished_ = true;
  }
}

std::optional<LaserScan> LogLidarSource::next(std::chrono::milliseconds /*timeout*/) {
  if (finished_) return std::nullopt;
  if (!pending_) pending_ = reader_.next_scan();
  if (!pending_) {
    finished_ = true;
    return std::nullopt;
  }
  last_ = std::move(pending_);
  pending_.reset();
  ++delivered_;
  return last_->scan;
}

lidar::LidarStats LogLidarSource::stats() const {
  lidar::LidarStats s;
  s.scans = delivered_;
  s.bad_frames = reader_.stats().malformed;
  s.last_error = reader_.stats().stream_error.empty() ? reader_.stats().first_error
                                                      : reader_.stats().stream_error;
  return s;
}

}  // namespace sensornet::logs

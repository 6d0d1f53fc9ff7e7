#pragma once
// A recorded CARMEN log as a lidar::LidarSource: the scans in file order, then finished().
// next() returns at once (pacing by the log's timestamps is the caller's business; see
// last_record() for the timestamp and poses of the scan just returned).

#include <filesystem>
#include <optional>
#include <string>

#include "sensornet/lidar/lidar_source.hpp"
#include "sensornet/logs/carmen_reader.hpp"

namespace sensornet::logs {

class LogLidarSource : public lidar::LidarSource {
 public:
  // Opens the log and reads ahead to its first scan (for info()). Throws
  // std::runtime_error if the file cannot be opened. Malformed lines are always skipped
  // and counted (options.on_malformed is forced to kSkip: next() never throws).
  explicit LogLidarSource(std::filesystem::path path, ReaderOptions options = {});

  std::optional<LaserScan> next(std::chrono::milliseconds timeout) override;
  bool finished() const override { return finished_; }
  // model "carmen-log", serial = the path; geometry and range_max of the first scan;
  // scan_time = 0 (unknown); beams = the first scan's beam count (0 if none).
  lidar::LidarInfo info() const override { return info_; }
  // scans delivered; bad_frames = malformed lines; last_error = the stream error if any,
  // else the first malformed line.
  lidar::LidarStats stats() const override;

  // The full record (poses, timestamps, index) of the scan next() last returned.
  const std::optional<ScanRecord>& last_record() const { return last_; }
  Progress progress() const { return reader_.progress(); }
  const LogStats& log_stats() const { return reader_.stats(); }

 private:
  CarmenReader reader_;
  std::optional<ScanRecord> pending_;
  std::optional<ScanRecord> last_;
  lidar::LidarInfo info_;
  uint64_t delivered_ = 0;
  bool finished_ = false;
};

}  // namespace sensornet::logs

#pragma once
// Streaming reader for CARMEN text logs (plain or gzip, detected transparently).
//
// Used messages:
//   FLASER n r1..rn x y theta odom_x odom_y odom_theta timestamp host logger_timestamp
//   ROBOTLASER1 laser_type start_angle fov angular_res max_range accuracy remission_mode
//               n r1..rn m rem1..remm laser_x laser_y laser_theta robot_x robot_y robot_theta
//               tv rv forward_safety side_safety turn_axis timestamp host logger_timestamp
//   ODOM x y theta tv rv accel timestamp host logger_timestamp
//   PARAM name value timestamp host logger_timestamp    (only with ReaderOptions::read_params)
// Everything else (PARAM by default, RLASER, RAWLASER*, NEFF, SYNC, TRUEPOS, '#' comments, blank
// lines) is skipped and counted, never an error.
//
// "No return" convention: a reading at or beyond the log's maximum range is kept as its
// raw value in LaserScan::ranges, and LaserScan::range_max is set to the largest float
// strictly below that threshold. A consumer that follows the ROS rule "a range is valid
// iff range_min <= r <= range_max" therefore treats every such reading as no return.
//
// Timestamps: real logs do not always have unique, increasing timestamps (the Orebro
// log's are all 0). Each ScanRecord says whether its timestamp was strictly greater than
// the previous scan's, and the reader keeps a running flag; callers that need an order
// must fall back to ScanRecord::index (the order of the scans in the file) when it is
// false.
//
// Not thread-safe; one reader per thread.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/laser_scan.hpp"
#include "sensornet/messages/odometry.hpp"

namespace sensornet::logs {

enum class MalformedPolicy {
  kSkip,   // count it, keep the first error message, go on (default)
  kThrow,  // throw std::runtime_error "FILE:LINE: ..."
};

// Automatic no-return thresholds (ReaderOptions::max_range == 0). CARMEN logs come from
// SICK LMS scanners whose error codes sit at the top of the range: 8183..8191 in cm mode
// (81.83..81.91 m: Intel, Freiburg) and 32759..32767 in mm mode (32.759..32.767 m:
// Orebro). Per scan: if any reading is >= 81.83 the threshold is 81.83 m; otherwise, if
// readings lie in [32.759, 32.768) and none above, it is 32.759 m; otherwise 81.83 m.
inline constexpr float kSickCmModeNoReturn = 81.83F;
inline constexpr float kSickMmModeNoReturn = 32.759F;
inline constexpr float kSickMmModeMax = 32.768F;

struct ReaderOptions {
  std::string sensor_id = "carmen";  // LaserScan::sensor_id
  std::string frame_id = "laser";    // LaserScan::header.frame_id
  MalformedPolicy on_malformed = MalformedPolicy::kSkip;
  // FLASER readings >= max_range mean "no return". 0 = automatic (see above). ROBOTLASER1
  // carries its own max_range field, which is used when this is 0.
  float max_range = 0.0F;
  float range_min = 0.0F;     // LaserScan::range_min (FLASER has none)
  bool read_odometry = true;  // false: ODOM lines are skipped like unknown types
  bool read_params = false;   // true: PARAM lines are delivered (robot and laser settings)
};

struct ScanRecord {
  LaserScan scan;          // stamp = timestamp; angles per the beam geometry rules
  Pose2D pose;             // laser pose: x y theta (corrected logs: reference pose;
                           // noisy logs: noisy odometry). ROBOTLASER1: laser_x..theta
  Pose2D odom_pose;        // FLASER: odom_x..theta. ROBOTLASER1: robot_x..theta
  double timestamp = 0.0;  // s, the message's timestamp field
  double logger_timestamp = 0.0;
  std::string host;
  uint64_t index = 0;          // 0-based order among the scans of the file
  uint64_t line = 0;           // 1-based line number in the (uncompressed) log
  bool stamp_in_order = true;  // timestamp > previous scan's (true for the first)
  std::string type;            // "FLASER" or "ROBOTLASER1"
  // ROBOTLASER1 only (0 for FLASER).
  double tv = 0.0;
  double rv = 0.0;
};

struct OdomRecord {
  Pose2D pose;
  double tv = 0.0;     // m/s
  double rv = 0.0;     // rad/s
  double accel = 0.0;  // m/s^2
  double timestamp = 0.0;
  double logger_timestamp = 0.0;
  std::string host;
  uint64_t index = 0;  // 0-based order among the ODOM messages
  uint64_t line = 0;
};

// A robot or laser setting, e.g. `robot_frontlaser_offset -0.04` (the laser's forward
// offset from the robot's centre, m). The value is kept as text ("on", "0.33").
struct ParamRecord {
  std::string name;
  std::string value;
  double timestamp = 0.0;
  uint64_t line = 0;
};

using LogEntry = std::variant<ScanRecord, OdomRecord, ParamRecord>;

struct LogStats {
  uint64_t lines = 0;            // lines read so far
  uint64_t scans = 0;            // FLASER + ROBOTLASER1 delivered
  uint64_t odometry = 0;         // ODOM delivered (or passed over by next_scan())
  uint64_t params = 0;           // PARAM delivered (read_params)
  uint64_t skipped = 0;          // unused types, comments, blank lines
  uint64_t malformed = 0;        // lines of a used type that failed to parse (kSkip)
  uint64_t stamp_anomalies = 0;  // scans whose timestamp was not > the previous one
  std::map<std::string, uint64_t, std::less<>> skipped_by_type;  // "#", "" (blank), "PARAM"...
  std::string first_error;   // first malformed line, "FILE:LINE: ..."
  std::string stream_error;  // truncated/corrupt gzip, read error: "FILE: ... offset N"
};

struct Progress {
  uint64_t bytes_read = 0;          // position in the file on disk (compressed offset for .gz;
                                    // granular to zlib's input buffer)
  uint64_t total_bytes = 0;         // size of the file on disk
  uint64_t uncompressed_bytes = 0;  // bytes of log text consumed
  bool compressed = false;
  double fraction() const {
    return total_bytes == 0 ? 1.0
                            : static_cast<double>(bytes_read) / static_cast<double>(total_bytes);
  }
};

// Beam geometry of an FLASER line with n readings (no angles in the line): angle_min =
// -pi/2; angle_increment = pi/180 for 180 or 181 beams, pi/360 for 360 or 361, otherwise
// pi/(n-1) (n readings spread over 180 degrees).
struct BeamGeometry {
  float angle_min = 0.0F;
  float angle_increment = 0.0F;
};
BeamGeometry flaser_geometry(std::size_t beams);

class CarmenReader {
 public:
  // Opens the file (plain or gzip). Throws std::runtime_error if it cannot be opened.
  explicit CarmenReader(std::filesystem::path path, ReaderOptions options = {});
  ~CarmenReader();
  CarmenReader(CarmenReader&&) noexcept;
  CarmenReader& operator=(CarmenReader&&) noexcept;
  CarmenReader(const CarmenReader&) = delete;
  CarmenReader& operator=(const CarmenReader&) = delete;

  // The next scan or odometry message; std::nullopt at the end of the stream (or after a
  // stream error, see stats().stream_error; with kThrow a stream error throws once
  // everything before it has been delivered).
  std::optional<LogEntry> next();
  // The next scan, passing over odometry (still counted in stats().odometry).
  std::optional<ScanRecord> next_scan();

  const LogStats& stats() const { return stats_; }
  Progress progress() const;
  // False once any scan's timestamp was not strictly greater than the previous scan's:
  // order by ScanRecord::index instead.
  bool timestamps_increasing() const { return stats_.stamp_anomalies == 0; }
  bool at_end() const { return at_end_; }
  const std::filesystem::path& path() const { return path_; }
  const ReaderOptions& options() const { return options_; }

 private:
  bool read_line(std::string& line);
  std::optional<LogEntry> parse(std::string_view line);
  void malformed(const std::string& what);
  void stream_failure(const std::string& what);

  struct Gz;
  std::filesystem::path path_;
  ReaderOptions options_;
  std::unique_ptr<Gz> gz_;
  LogStats stats_;
  uint64_t total_bytes_ = 0;
  bool at_end_ = false;
  bool pending_throw_ = false;
  std::optional<double> last_scan_timestamp_;
  std::string line_;
};

// Parse one line with no file context (for tests and tools). Returns std::nullopt for a
// type that is skipped; throws std::runtime_error for a malformed line of a used type.
std::optional<LogEntry> parse_line(std::string_view line, const ReaderOptions& options = {});

// A whole log in memory (the real logs are a few MB of text; use CarmenReader to stream).
struct ScanLog {
  std::vector<ScanRecord> scans;
  std::vector<OdomRecord> odometry;
  std::vector<ParamRecord> params;  // with ReaderOptions::read_params
  LogStats stats;
  bool timestamps_increasing = true;  // false: order by index, not by timestamp
};
ScanLog read_log(const std::filesystem::path& path, const ReaderOptions& options = {});

// Conversion to the application message (twist: vx = tv, omega = rv; no covariance).
Odometry to_odometry(const OdomRecord& record, std::string robot_id);

}  // namespace sensornet::logs

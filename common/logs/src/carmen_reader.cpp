#include "sensornet/logs/carmen_reader.hpp"

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace sensornet::logs {

namespace {

constexpr std::size_t kMaxBeams = 100'000;  // sanity bound on n and m

// Thrown by the parsers; turned into "FILE:LINE: ..." by the reader.
struct ParseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  const auto is_space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  };
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

class Fields {
 public:
  Fields(std::string_view type, const std::vector<std::string_view>& tokens)
      : type_(type), tokens_(tokens) {}

  double number(std::size_t i, std::string_view name) const {
    const std::string_view tok = tokens_.at(i);
    double value = 0.0;
    const char* end = tok.data() + tok.size();
    const auto [ptr, ec] = std::from_chars(tok.data(), end, value);
    if (ec != std::errc{} || ptr != end) {
      throw ParseError(std::string(type_) + ": field " + std::to_string(i) + " (" +
                       std::string(name) + ") is not a number: '" + std::string(tok) + "'");
    }
    return value;
  }

  bool is_number(std::size_t i) const {
    const std::string_view tok = tokens_.at(i);
    double value = 0.0;
    const char* end = tok.data() + tok.size();
    const auto [ptr, ec] = std::from_chars(tok.data(), end, value);
    return ec == std::errc{} && ptr == end;
  }

  // "timestamp host logger_timestamp" (CARMEN) or "timestamp logger_timestamp host"
  // (as some tools write, e.g. the CSM/MbICP logs): fields i+1 and i+2.
  void host_and_logger(std::size_t i, std::string& host, double& logger) const {
    if (is_number(i + 1) && !is_number(i + 2)) {
      logger = number(i + 1, "logger_timestamp");
      host = std::string(text(i + 2));
    } else {
      host = std::string(text(i + 1));
      logger = number(i + 2, "logger_timestamp");
    }
  }

  std::size_t count(std::size_t i, std::string_view name) const {
    const std::string_view tok = tokens_.at(i);
    std::size_t value = 0;
    const char* end = tok.data() + tok.size();
    const auto [ptr, ec] = std::from_chars(tok.data(), end, value);
    if (ec != std::errc{} || ptr != end || value > kMaxBeams) {
      throw ParseError(std::string(type_) + ": field " + std::to_string(i) + " (" +
                       std::string(name) + ") is not a beam count: '" + std::string(tok) + "'");
    }
    return value;
  }

  void require(std::size_t expected) const {
    if (tokens_.size() != expected) {
      throw ParseError(std::string(type_) + ": expected " + std::to_string(expected) +
                       " fields, got " + std::to_string(tokens_.size()));
    }
  }

  void require_at_least(std::size_t expected) const {
    if (tokens_.size() < expected) {
      throw ParseError(std::string(type_) + ": expected at least " + std::to_string(expected) +
                       " fields, got " + std::to_string(tokens_.size()));
    }
  }

  std::string_view text(std::size_t i) const { return tokens_.at(i); }

 private:
  std::string_view type_;
  const std::vector<std::string_view>& tokens_;
};

float below(float threshold) { return std::nextafter(threshold, 0.0F); }

float auto_threshold(const std::vector<float>& ranges) {
  bool mm_codes = false;
  bool above_mm = false;
  for (const float r : ranges) {
    if (r >= kSickCmModeNoReturn) return kSickCmModeNoReturn;
    if (r >= kSickMmModeMax) above_mm = true;
    if (r >= kSickMmModeNoReturn && r < kSickMmModeMax) mm_codes = true;
  }
  return (mm_codes && !above_mm) ? kSickMmModeNoReturn : kSickCmModeNoReturn;
}

void fill_ranges(const Fields& f, std::size_t first, std::size_t n, std::vector<float>& out) {
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<float>(f.number(first + i, "range"));
}

Pose2D pose_at(const Fields& f, std::size_t i, std::string_view name) {
  return Pose2D{f.number(i, name), f.number(i + 1, name), f.number(i + 2, name)};
}

void finish_scan(ScanRecord& rec, const ReaderOptions& options, float threshold) {
  rec.scan.header.stamp = Time::from_seconds(rec.timestamp);
  rec.scan.header.frame_id = options.frame_id;
  rec.scan.sensor_id = options.sensor_id;
  rec.scan.range_min = options.range_min;
  rec.scan.range_max = below(threshold);
}

ScanRecord parse_flaser(const Fields& f, const ReaderOptions& options) {
  f.require_at_least(2);
  const std::size_t n = f.count(1, "n");
  f.require(n + 11);
  ScanRecord rec;
  rec.type = "FLASER";
  fill_ranges(f, 2, n, rec.scan.ranges);
  const BeamGeometry g = flaser_geometry(n);
  rec.scan.angle_min = g.angle_min;
  rec.scan.angle_increment = g.angle_increment;
  rec.pose = pose_at(f, n + 2, "x y theta");
  rec.odom_pose = pose_at(f, n + 5, "odom_x odom_y odom_theta");
  rec.timestamp = f.number(n + 8, "timestamp");
  f.host_and_logger(n + 8, rec.host, rec.logger_timestamp);
  const float threshold =
      options.max_range > 0.0F ? options.max_range : auto_threshold(rec.scan.ranges);
  finish_scan(rec, options, threshold);
  return rec;
}

ScanRecord parse_robotlaser1(const Fields& f, const ReaderOptions& options) {
  f.require_at_least(9);
  ScanRecord rec;
  rec.type = "ROBOTLASER1";
  const double start_angle = f.number(2, "start_angle");
  (void)f.number(3, "fov");
  const double angular_res = f.number(4, "angular_res");
  const double line_max_range = f.number(5, "max_range");
  const std::size_t n = f.count(8, "n");
  f.require_at_least(10 + n);
  const std::size_t m = f.count(9 + n, "m");
  f.require(10 + n + m + 14);
  fill_ranges(f, 9, n, rec.scan.ranges);
  if (m == n && m > 0) {
    rec.scan.intensities.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      rec.scan.intensities[i] = static_cast<float>(f.number(10 + n + i, "remission"));
    }
  } else {
    for (std::size_t i = 0; i < m; ++i) (void)f.number(10 + n + i, "remission");
  }
  const std::size_t k = 10 + n + m;
  rec.scan.angle_min = static_cast<float>(start_angle);
  rec.scan.angle_increment = static_cast<float>(angular_res);
  rec.pose = pose_at(f, k, "laser_x laser_y laser_theta");
  rec.odom_pose = pose_at(f, k + 3, "robot_x robot_y robot_theta");
  rec.tv = f.number(k + 6, "tv");
  rec.rv = f.number(k + 7, "rv");
  (void)f.number(k + 8, "forward_safety");
  (void)f.number(k + 9, "side_safety");
  (void)f.number(k + 10, "turn_axis");
  rec.timestamp = f.number(k + 11, "timestamp");
  f.host_and_logger(k + 11, rec.host, rec.logger_timestamp);
  float threshold = options.max_range;
  if (threshold <= 0.0F) {
    threshold =
        line_max_range > 0.0 ? static_cast<float>(line_max_range) : auto_threshold(rec.scan.ranges);
  }
  finish_scan(rec, options, threshold);
  return rec;
}

OdomRecord parse_odom(const Fields& f) {
  f.require(10);
  OdomRecord rec;
  rec.pose = pose_at(f, 1, "x y theta");
  rec.tv = f.number(4, "tv");
  rec.rv = f.number(5, "rv");
  rec.accel = f.number(6, "accel");
  rec.timestamp = f.number(7, "timestamp");
  f.host_and_logger(7, rec.host, rec.logger_timestamp);
  return rec;
}

// PARAM name value timestamp host logger_timestamp. Older logs have no time fields.
ParamRecord parse_param(const Fields& f, std::size_t fields) {
  if (fields < 3)
    throw ParseError("PARAM: expected at least 3 fields, got " + std::to_string(fields));
  ParamRecord rec;
  rec.name = std::string(f.text(1));
  rec.value = std::string(f.text(2));
  if (fields >= 4 && f.is_number(3)) rec.timestamp = f.number(3, "timestamp");
  return rec;
}

enum class Kind { kSkip, kFlaser, kRobotLaser1, kOdom, kParam };

// Returns the kind and the type name used for skip counts.
Kind classify(const std::vector<std::string_view>& tokens, const ReaderOptions& options,
              std::string_view& type) {
  if (tokens.empty()) {
    type = "";
    return Kind::kSkip;
  }
  type = tokens.front();
  if (type.front() == '#') {
    type = "#";
    return Kind::kSkip;
  }
  if (type == "FLASER") return Kind::kFlaser;
  if (type == "ROBOTLASER1") return Kind::kRobotLaser1;
  if (type == "ODOM" && options.read_odometry) return Kind::kOdom;
  if (type == "PARAM" && options.read_params) return Kind::kParam;
  return Kind::kSkip;
}

std::optional<LogEntry> parse_tokens(Kind kind, std::string_view type,
                                     const std::vector<std::string_view>& tokens,
                                     const ReaderOptions& options) {
  const Fields f(type, tokens);
  switch (kind) {
    case Kind::kFlaser: return LogEntry{parse_flaser(f, options)};
    case Kind::kRobotLaser1: return LogEntry{parse_robotlaser1(f, options)};
    case Kind::kOdom: return LogEntry{parse_odom(f)};
    case Kind::kParam: return LogEntry{parse_param(f, tokens.size())};
    case Kind::kSkip: break;
  }
  return std::nullopt;
}

}  // namespace

BeamGeometry flaser_geometry(std::size_t beams) {
  constexpr double kPi = std::numbers::pi;
  BeamGeometry g;
  g.angle_min = static_cast<float>(-kPi / 2.0);
  if (beams == 180 || beams == 181) {
    g.angle_increment = static_cast<float>(kPi / 180.0);
  } else if (beams == 360 || beams == 361) {
    g.angle_increment = static_cast<float>(kPi / 360.0);
  } else if (beams >= 2) {
    g.angle_increment = static_cast<float>(kPi / static_cast<double>(beams - 1));
  }
  return g;
}

std::optional<LogEntry> parse_line(std::string_view line, const ReaderOptions& options) {
  const auto tokens = split(line);
  std::string_view type;
  const Kind kind = classify(tokens, options, type);
  if (kind == Kind::kSkip) return std::nullopt;
  try {
    return parse_tokens(kind, type, tokens, options);
  } catch (const ParseError& e) {
    throw std::runtime_error(e.what());
  }
}

struct CarmenReader::Gz {
  gzFile file = nullptr;
  ~Gz() {
    if (file != nullptr) gzclose(file);
  }
};

CarmenReader::CarmenReader(std::filesystem::path path, ReaderOptions options)
    : path_(std::move(path)), options_(std::move(options)), gz_(std::make_unique<Gz>()) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path_, ec);
  if (ec) {
    throw std::runtime_error(path_.string() + ": cannot open CARMEN log: " + ec.message());
  }
  total_bytes_ = size;
  gz_->file = gzopen(path_.c_str(), "rb");
  if (gz_->file == nullptr) {
    throw std::runtime_error(path_.string() + ": cannot open CARMEN log");
  }
  gzbuffer(gz_->file, 64 * 1024);
}

CarmenReader::~CarmenReader() = default;
CarmenReader::CarmenReader(CarmenReader&&) noexcept = default;
CarmenReader& CarmenReader::operator=(CarmenReader&&) noexcept = default;

Progress CarmenReader::progress() const {
  Progress p;
  p.total_bytes = total_bytes_;
  if (gz_ && gz_->file != nullptr) {
    p.compressed = gzdirect(gz_->file) == 0;
    const auto offset = gzoffset(gz_->file);
    const auto tell = gztell(gz_->file);
    p.bytes_read = offset > 0 ? static_cast<uint64_t>(offset) : 0;
    p.uncompressed_bytes = tell > 0 ? static_cast<uint64_t>(tell) : 0;
  }
  if (at_end_ && stats_.stream_error.empty()) p.bytes_read = total_bytes_;
  if (p.bytes_read > p.total_bytes) p.bytes_read = p.total_bytes;
  return p;
}

void CarmenReader::stream_failure(const std::string& what) {
  const auto offset = gzoffset(gz_->file);
  const auto tell = gztell(gz_->file);
  stats_.stream_error = path_.string() + ": " + what + " at compressed byte offset " +
                        std::to_string(offset) + " (uncompressed offset " + std::to_string(tell) +
                        ", after line " + std::to_string(stats_.lines) + ")";
  if (options_.on_malformed == MalformedPolicy::kThrow) pending_throw_ = true;
}

bool CarmenReader::read_line(std::string& line) {
  line.clear();
  if (at_end_) return false;
  char buf[16 * 1024];
  for (;;) {
    const char* got = gzgets(gz_->file, buf, static_cast<int>(sizeof buf));
    if (got == nullptr) break;
    line.append(got);
    if (!line.empty() && line.back() == '\n') return true;
  }
  int err = Z_OK;
  const char* msg = gzerror(gz_->file, &err);
  at_end_ = true;
  if (err != Z_OK && err != Z_STREAM_END) {
    // A partial last line belongs to the damaged part: dropped.
    stream_failure(std::string("truncated or corrupt log (") + (msg != nullptr ? msg : "?") + ")");
    line.clear();
    return false;
  }
  return !line.empty();  // a last line without '\n'
}

void CarmenReader::malformed(const std::string& what) {
  const std::string message = path_.string() + ":" + std::to_string(stats_.lines) + ": " + what;
  if (options_.on_malformed == MalformedPolicy::kThrow) throw std::runtime_error(message);
  ++stats_.malformed;
  if (stats_.first_error.empty()) stats_.first_error = message;
}

std::optional<LogEntry> CarmenReader::next() {
  while (read_line(line_)) {
    ++stats_.lines;
    const auto tokens = split(line_);
    std::string_view type;
    const Kind kind = classify(tokens, options_, type);
    if (kind == Kind::kSkip) {
      ++stats_.skipped;
      auto it = stats_.skipped_by_type.find(type);
      if (it == stats_.skipped_by_type.end()) {
        stats_.skipped_by_type.emplace(std::string(type), 1);
      } else {
        ++it->second;
      }
      continue;
    }
    std::optional<LogEntry> entry;
    try {
      entry = parse_tokens(kind, type, tokens, options_);
    } catch (const ParseError& e) {
      malformed(e.what());
      continue;
    }
    if (auto* scan = std::get_if<ScanRecord>(&*entry)) {
      scan->index = stats_.scans++;
      scan->line = stats_.lines;
      scan->stamp_in_order = !last_scan_timestamp_ || scan->timestamp > *last_scan_timestamp_;
      if (!scan->stamp_in_order) ++stats_.stamp_anomalies;
      last_scan_timestamp_ = scan->timestamp;
    } else if (auto* odom = std::get_if<OdomRecord>(&*entry)) {
      odom->index = stats_.odometry++;
      odom->line = stats_.lines;
    } else if (auto* param = std::get_if<ParamRecord>(&*entry)) {
      ++stats_.params;
      param->line = stats_.lines;
    }
    return entry;
  }
  if (pending_throw_) {
    pending_throw_ = false;
    throw std::runtime_error(stats_.stream_error);
  }
  return std::nullopt;
}

std::optional<ScanRecord> CarmenReader::next_scan() {
  while (auto entry = next()) {
    if (auto* scan = std::get_if<ScanRecord>(&*entry)) return std::move(*scan);
  }
  return std::nullopt;
}

ScanLog read_log(const std::filesystem::path& path, const ReaderOptions& options) {
  ScanLog log;
  CarmenReader reader(path, options);
  while (auto entry = reader.next()) {
    if (auto* scan = std::get_if<ScanRecord>(&*entry)) {
      log.scans.push_back(std::move(*scan));
    } else if (auto* odom = std::get_if<OdomRecord>(&*entry)) {
      log.odometry.push_back(std::move(*odom));
    } else {
      log.params.push_back(std::get<ParamRecord>(std::move(*entry)));
    }
  }
  log.stats = reader.stats();
  log.timestamps_increasing = reader.timestamps_increasing();
  return log;
}

Odometry to_odometry(const OdomRecord& record, std::string robot_id) {
  Odometry odom;
  odom.header.stamp = Time::from_seconds(record.timestamp);
  odom.header.frame_id = "odom";
  odom.robot_id = std::move(robot_id);
  odom.pose.pose = record.pose;
  odom.twist.vx = record.tv;
  odom.twist.omega = record.rv;
  return odom;
}

}  // namespace sensornet::logs

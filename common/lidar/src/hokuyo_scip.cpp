#include "sensornet/lidar/hokuyo_scip.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <thread>

namespace sensornet::lidar {
namespace {

// A handshake or command failure (refused, malformed, no answer).
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// URG error codes are values below 20 mm (e.g. 0..19 on the URG-04LX).
constexpr uint32_t kFirstValidRange = 20;

std::string without_lf(const std::string& command) {
  std::string out = command;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

const std::string* find_field(const std::vector<std::pair<std::string, std::string>>& fields,
                              const std::string& key) {
  for (const auto& [k, v] : fields) {
    if (k == key) return &v;
  }
  return nullptr;
}

// PP values: "600" or "600[rpm]"-style suffixes; the leading integer counts.
std::optional<int> leading_int(const std::string& s) {
  int v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || ptr == s.data()) return std::nullopt;
  return v;
}

std::chrono::milliseconds left_until(std::chrono::steady_clock::time_point deadline) {
  return std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
}

}  // namespace

HokuyoScip::HokuyoScip(HokuyoOptions options) : options_(std::move(options)) {
  backoff_ = options_.reopen_backoff;
  try {
    if (options_.cluster < 1 || options_.cluster > 99) {
      throw ProtocolError(options_.device + ": cluster count " + std::to_string(options_.cluster) +
                          " is outside 1..99");
    }
    if (options_.interval < 0 || options_.interval > 9) {
      throw ProtocolError(options_.device + ": scan interval " + std::to_string(options_.interval) +
                          " is outside 0..9");
    }
    if (!SerialPort::supported_baud(options_.baud)) {
      throw ProtocolError(options_.device + ": unsupported baud rate " +
                          std::to_string(options_.baud));
    }
    connect();
  } catch (const std::exception& e) {
    port_.close();
    throw std::runtime_error(std::string("Hokuyo SCIP 2.0: ") + e.what());
  }
}

HokuyoScip::~HokuyoScip() { stop(); }

void HokuyoScip::stop() noexcept {
  if (stopped_) return;
  stopped_ = true;
  if (!port_.is_open()) return;
  try {
    (void)transact("QT\n",
                   Clock::now() + std::min(options_.read_timeout, std::chrono::milliseconds{500}));
  } catch (const std::exception&) {
    // Closing is what matters; the device stops streaming when it is unplugged anyway.
  }
  port_.close();
}

void HokuyoScip::connect() {
  port_.open(options_.device, options_.baud);
  splitter_.reset();
  handshake();
  start_acquisition();
  last_rx_ = Clock::now();
  stall_checked_ = false;
}

void HokuyoScip::handshake() {
  const auto per_command = [this] { return Clock::now() + options_.read_timeout; };
  // A previous user may have left the device streaming: stop it. No answer is tolerated
  // (an old SCIP 1.1 firmware does not know QT).
  try {
    (void)transact("QT\n", per_command());
  } catch (const ProtocolError&) {
  }
  // Switch a SCIP 1.1 device to 2.0; a 2.0 device answers with a status of its own.
  try {
    (void)transact("SCIP2.0\n", per_command());
  } catch (const ProtocolError&) {
  }

  HokuyoDeviceInfo dev;
  std::string error;
  const scip::Response vv = transact("VV\n", per_command());
  if (vv.status != "00") {
    throw ProtocolError(options_.device + ": VV refused with status " + vv.status);
  }
  auto vv_fields = scip::parse_fields(vv.body, error);
  if (!vv_fields) throw ProtocolError(options_.device + ": VV answer: " + error);
  const auto get = [](const auto& fields, const char* key) {
    const std::string* v = find_field(fields, key);
    return v ? *v : std::string{};
  };
  dev.vendor = get(*vv_fields, "VEND");
  dev.product = get(*vv_fields, "PROD");
  dev.firmware = get(*vv_fields, "FIRM");
  dev.protocol = get(*vv_fields, "PROT");
  dev.serial = get(*vv_fields, "SERI");

  const scip::Response pp = transact("PP\n", per_command());
  if (pp.status != "00") {
    throw ProtocolError(options_.device + ": PP refused with status " + pp.status);
  }
  auto pp_fields = scip::parse_fields(pp.body, error);
  if (!pp_fields) throw ProtocolError(options_.device + ": PP answer: " + error);
  dev.model = get(*pp_fields, "MODL");
  const std::array<std::pair<const char*, int*>, 7> numbers{{{"DMIN", &dev.dmin},
                                                             {"DMAX", &dev.dmax},
                                                             {"ARES", &dev.ares},
                                                             {"AMIN", &dev.amin},
                                                             {"AMAX", &dev.amax},
                                                             {"AFRT", &dev.afrt},
                                                             {"SCAN", &dev.scan_rpm}}};
  for (const auto& [key, out] : numbers) {
    const std::string* v = find_field(*pp_fields, key);
    auto n = v ? leading_int(*v) : std::nullopt;
    if (!n) throw ProtocolError(options_.device + ": PP answer lacks a numeric " + key);
    *out = *n;
  }
  if (dev.ares <= 0 || dev.amin > dev.amax || dev.scan_rpm <= 0) {
    throw ProtocolError(options_.device + ": PP answer is inconsistent (ARES " +
                        std::to_string(dev.ares) + ", AMIN " + std::to_string(dev.amin) +
                        ", AMAX " + std::to_string(dev.amax) + ", SCAN " +
                        std::to_string(dev.scan_rpm) + ")");
  }

  // II is informational (state, laser, clock); older firmware may not know it.
  try {
    const scip::Response ii = transact("II\n", per_command());
    if (ii.status == "00") {
      if (auto fields = scip::parse_fields(ii.body, error)) dev.state = std::move(*fields);
    }
  } catch (const ProtocolError&) {
  }

  (void)splitter_.take_resyncs();  // leftovers of an old stream are not faults of ours
  std::lock_guard lock(mutex_);
  device_ = std::move(dev);
}

void HokuyoScip::start_acquisition() {
  HokuyoDeviceInfo dev = device();
  scip::ScanRequest r;
  r.start_step = options_.start_step.value_or(dev.amin);
  r.end_step = options_.end_step.value_or(dev.amax);
  r.cluster = options_.cluster;
  r.interval = options_.interval;
  r.scans = 0;
  r.encoding = options_.encoding;
  if (r.start_step < 0 || r.start_step > r.end_step || r.end_step > dev.amax) {
    throw ProtocolError(options_.device + ": step range " + std::to_string(r.start_step) + ".." +
                        std::to_string(r.end_step) + " is outside 0.." + std::to_string(dev.amax));
  }
  request_ = r;

  if (options_.mode == AcquisitionMode::kContinuous) {
    const std::string command = scip::continuous_command(r);
    const scip::Response ack = transact(command, Clock::now() + options_.read_timeout);
    if (ack.status != "00") {
      throw ProtocolError(options_.device + ": " + without_lf(command) + " refused with status " +
                          ack.status);
    }
    scan_echo_ = without_lf(command);  // the splitter keeps waiting for this echo
  } else {
    const scip::Response bm = transact("BM\n", Clock::now() + options_.read_timeout);
    if (bm.status != "00" && bm.status != "02") {  // 02: laser already on
      throw ProtocolError(options_.device + ": BM refused with status " + bm.status);
    }
    scan_echo_ = without_lf(scip::single_command(r));
  }

  const double step_angle = 2.0 * std::numbers::pi / dev.ares;
  const double scan_time = 60.0 / dev.scan_rpm;
  LidarInfo info;
  info.model = dev.model;
  info.serial = dev.serial;
  info.angle_min = static_cast<float>((r.start_step - dev.afrt) * step_angle);
  info.angle_increment = static_cast<float>(step_angle * r.cluster);
  info.range_min = static_cast<float>(dev.dmin / 1000.0);
  info.range_max = static_cast<float>(dev.dmax / 1000.0);
  info.scan_time = static_cast<float>(scan_time);
  info.beams = static_cast<uint32_t>(scip::value_count(r));
  time_increment_ = static_cast<float>(scan_time / dev.ares * r.cluster);
  std::lock_guard lock(mutex_);
  info_ = info;
}

scip::Response HokuyoScip::transact(const std::string& command, Clock::time_point deadline) {
  const std::string echo = without_lf(command);
  splitter_.expect(echo);
  port_.write_all(command, options_.read_timeout);
  std::string problem;
  for (;;) {
    while (auto frame = splitter_.next()) {
      if (frame->truncated) {
        problem = "truncated answer";
        continue;
      }
      std::string error;
      auto response = scip::parse_response(frame->lines, error);
      if (!response) {
        problem = error;
        continue;
      }
      return std::move(*response);
    }
    if (!read_into_splitter(deadline)) {
      throw ProtocolError(options_.device + ": no valid answer to " + echo +
                          (problem.empty() ? std::string{} : " (" + problem + ")"));
    }
  }
}

bool HokuyoScip::read_into_splitter(Clock::time_point deadline) {
  std::array<char, 4096> buffer{};
  for (;;) {
    // Past the deadline, still take what is already waiting (it is not silence).
    const auto left = std::max(left_until(deadline), std::chrono::milliseconds{0});
    const std::size_t n = port_.read_some(buffer.data(), buffer.size(), left);
    if (n == 0 && Clock::now() >= deadline) return false;
    if (n > 0) {
      splitter_.feed(std::string_view(buffer.data(), n));
      last_rx_ = Clock::now();
      stall_checked_ = false;
      return true;
    }
  }
}

std::optional<HokuyoScan> HokuyoScip::next_scan(std::chrono::milliseconds timeout) {
  if (stopped_) return std::nullopt;
  const auto deadline = Clock::now() + timeout;
  int single_failures = 0;
  for (;;) {
    if (!port_.is_open()) {
      if (!try_reopen(deadline)) break;
      continue;
    }
    try {
      if (options_.mode == AcquisitionMode::kContinuous) {
        auto scan = drain_frames();
        if (scan) return scan;
        const auto stall_at = last_rx_ + options_.stall_timeout;
        if (read_into_splitter(std::min(deadline, stall_at))) continue;
        const auto now = Clock::now();
        if (now >= stall_at) {
          if (!port_.path_still_names_device()) {
            fault(options_.device + ": device path disappeared or changed");
            continue;
          }
          if (stall_checked_) {
            fault(options_.device + ": no data for " +
                  std::to_string(2 * options_.stall_timeout.count()) + " ms while streaming");
            continue;
          }
          stall_checked_ = true;
          last_rx_ = now;  // give it one more period
        }
        if (now >= deadline) break;
      } else {
        const std::string command = scan_echo_ + "\n";
        const auto answer_by = std::min(deadline, Clock::now() + options_.read_timeout);
        scip::Response r;
        try {
          r = transact(command, answer_by);
        } catch (const ProtocolError& e) {
          set_error(e.what());
          if (!port_.path_still_names_device()) {
            fault(options_.device + ": device path disappeared or changed");
            continue;
          }
          if (++single_failures >= 3) {
            fault(options_.device + ": " + scan_echo_ + " unanswered 3 times");
            continue;
          }
          if (Clock::now() >= deadline) break;
          continue;
        }
        collect_resyncs();
        std::string error;
        if (r.status != "00") {
          set_error(options_.device + ": " + scan_echo_ + " answered with status " + r.status);
          if (Clock::now() >= deadline) break;
          continue;
        }
        auto data =
            scip::parse_scan_body(r.body, request_.encoding, scip::value_count(request_), error);
        if (!data) {
          {
            std::lock_guard lock(mutex_);
            ++stats_.bad_frames;
            stats_.last_error = options_.device + ": bad " + scan_echo_ + " answer: " + error;
          }
          if (Clock::now() >= deadline) break;
          continue;
        }
        auto scan = to_scan(*data, std::chrono::system_clock::now());
        std::lock_guard lock(mutex_);
        ++stats_.scans;
        return scan;
      }
    } catch (const SerialError& e) {
      fault(e.what());
    }
  }
  std::lock_guard lock(mutex_);
  ++stats_.timeouts;
  return std::nullopt;
}

std::optional<LaserScan> HokuyoScip::next(std::chrono::milliseconds timeout) {
  auto scan = next_scan(timeout);
  if (!scan) return std::nullopt;
  return std::move(scan->scan);
}

std::optional<HokuyoScan> HokuyoScip::drain_frames() {
  while (auto frame = splitter_.next()) {
    collect_resyncs();
    auto scan = handle_frame(std::move(*frame));
    if (scan) {
      std::lock_guard lock(mutex_);
      ++stats_.scans;
      return scan;
    }
  }
  collect_resyncs();
  return std::nullopt;
}

std::optional<HokuyoScan> HokuyoScip::handle_frame(scip::FrameSplitter::Frame frame) {
  const auto received = std::chrono::system_clock::now();
  const auto bad = [this](const std::string& why) {
    std::lock_guard lock(mutex_);
    ++stats_.bad_frames;
    stats_.last_error = options_.device + ": bad " + scan_echo_ + " frame: " + why;
  };
  if (frame.truncated) {
    bad("truncated");
    return std::nullopt;
  }
  std::string error;
  auto response = scip::parse_response(frame.lines, error);
  if (!response) {
    bad(error);
    return std::nullopt;
  }
  if (response->status == "00") return std::nullopt;  // the acknowledgement of MD/MS
  if (response->status != "99") {
    set_error(options_.device + ": " + scan_echo_ + " stream reported status " + response->status);
    return std::nullopt;
  }
  auto data =
      scip::parse_scan_body(response->body, request_.encoding, scip::value_count(request_), error);
  if (!data) {
    bad(error);
    return std::nullopt;
  }
  return to_scan(*data, received);
}

std::optional<HokuyoScan> HokuyoScip::to_scan(
    const scip::ScanData& data, std::chrono::system_clock::time_point received) const {
  LidarInfo info;
  {
    std::lock_guard lock(mutex_);
    info = info_;
  }
  HokuyoScan out;
  out.device_stamp_ms = data.timestamp_ms;
  out.received = received;
  LaserScan& s = out.scan;
  const auto half_scan = std::chrono::duration_cast<std::chrono::system_clock::duration>(
      std::chrono::duration<double>(info.scan_time / 2.0F));
  s.header.stamp = Time::from_nanoseconds(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                              (received - half_scan).time_since_epoch())
                                              .count());
  s.header.frame_id = options_.frame_id;
  s.sensor_id = options_.sensor_id.empty() ? info.serial : options_.sensor_id;
  s.angle_min = info.angle_min;
  s.angle_increment = info.angle_increment;
  s.scan_time = info.scan_time;
  s.time_increment = time_increment_;
  s.range_min = info.range_min;
  s.range_max = info.range_max;
  s.ranges.reserve(data.values.size());
  for (uint32_t mm : data.values) {
    s.ranges.push_back(mm < kFirstValidRange ? std::numeric_limits<float>::infinity()
                                             : static_cast<float>(mm / 1000.0));
  }
  return out;
}

void HokuyoScip::fault(const std::string& what) {
  set_error(what);
  port_.close();
  splitter_.reset();
  next_reopen_ = Clock::now() + backoff_;
}

bool HokuyoScip::try_reopen(Clock::time_point deadline) {
  if (Clock::now() < next_reopen_) {
    std::this_thread::sleep_until(std::min(next_reopen_, deadline));
    if (Clock::now() < next_reopen_) return false;
  }
  try {
    connect();
    backoff_ = options_.reopen_backoff;
    std::lock_guard lock(mutex_);
    ++stats_.reopens;
    return true;
  } catch (const std::exception& e) {
    port_.close();
    set_error(std::string("reopen failed: ") + e.what());
    backoff_ = std::min(backoff_ * 2, options_.reopen_backoff_max);
    next_reopen_ = Clock::now() + backoff_;
    return Clock::now() < deadline;
  }
}

void HokuyoScip::set_error(std::string what) {
  std::lock_guard lock(mutex_);
  stats_.last_error = std::move(what);
}

void HokuyoScip::collect_resyncs() {
  const uint64_t n = splitter_.take_resyncs();
  if (n == 0) return;
  std::lock_guard lock(mutex_);
  stats_.resyncs += n;
}

LidarInfo HokuyoScip::info() const {
  std::lock_guard lock(mutex_);
  return info_;
}

LidarStats HokuyoScip::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

HokuyoDeviceInfo HokuyoScip::device() const {
  std::lock_guard lock(mutex_);
  return device_;
}

}  // namespace sensornet::lidar

#pragma once
// Hokuyo URG driver speaking SCIP 2.0 over a serial device (USB CDC-ACM: /dev/ttyACM*).
//
// Scan conventions (LaserScan):
//  - angle(step) = (step - AFRT) * 2π / ARES; angle_min = angle(start step),
//    angle_increment = 2π / ARES * cluster (beam i covers steps start + i*cluster ...).
//  - ranges in metres; URG error codes (values < 20 mm) become +infinity ("no return").
//    Other values are kept as reported, also above DMAX (consumers clip at range_max).
//  - Not thread-safe except info(), stats() and device(), which may be called from any
//    thread while another one calls next().
//  - range_min/max = DMIN/DMAX in metres; scan_time = 60 / SCAN rpm;
//    time_increment = scan_time / ARES * cluster.
//  - header.stamp = host receive time (system clock) minus half a scan. The device's own
//    24-bit millisecond clock is kept in HokuyoScan::device_stamp_ms for later clock-offset
//    estimation.

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sensornet/lidar/lidar_source.hpp"
#include "sensornet/lidar/scip_codec.hpp"
#include "sensornet/lidar/serial_port.hpp"

namespace sensornet::lidar {

enum class AcquisitionMode : uint8_t {
  kContinuous,  // MD/MS with unlimited scans: the device streams
  kSingle,      // GD/GS: one request per next()
};

struct HokuyoOptions {
  std::string device = "/dev/ttyACM0";
  int baud = 115200;  // USB URGs ignore it; set anyway
  AcquisitionMode mode = AcquisitionMode::kContinuous;
  // kThreeChar: MD/GD (ranges up to 262 m). kTwoChar: MS/GS (≤ 4095 mm, less traffic).
  scip::Encoding encoding = scip::Encoding::kThreeChar;
  std::optional<int> start_step;  // default: the device's AMIN
  std::optional<int> end_step;    // default: the device's AMAX
  int cluster = 1;                // adjacent steps merged per beam, 1..99
  int interval = 0;               // MD/MS: scans skipped between transmitted ones, 0..9
  std::string frame_id = "laser";
  std::string sensor_id;  // LaserScan::sensor_id; empty: the device serial number
  // Bound for one command's answer (handshake, GD) and for writes.
  std::chrono::milliseconds read_timeout{1000};
  // Streaming silent this long: the device is checked (path gone → reopen) and, if still
  // silent for another period, reopened.
  std::chrono::milliseconds stall_timeout{2000};
  std::chrono::milliseconds reopen_backoff{100};       // first wait before reopening
  std::chrono::milliseconds reopen_backoff_max{5000};  // doubles up to this
};

// What the handshake learnt (VV, PP, II).
struct HokuyoDeviceInfo {
  std::string vendor, product, firmware, protocol, serial;  // VV
  std::string model;                                        // PP MODL
  int dmin = 0, dmax = 0;                                   // mm
  int ares = 0, amin = 0, amax = 0, afrt = 0;               // steps
  int scan_rpm = 0;
  std::vector<std::pair<std::string, std::string>> state;  // II fields (empty if unsupported)
};

// A scan with what LaserScan has no field for.
struct HokuyoScan {
  LaserScan scan;
  uint32_t device_stamp_ms = 0;  // device clock (24 bits, wraps ~4.66 h)
  std::chrono::system_clock::time_point received;
};

class HokuyoScip final : public LidarSource {
 public:
  // Opens the device, handshakes, starts acquisition. Throws std::runtime_error naming the
  // device path when it cannot be opened or the handshake is refused.
  explicit HokuyoScip(HokuyoOptions options);
  ~HokuyoScip() override;  // stop()
  HokuyoScip(const HokuyoScip&) = delete;
  HokuyoScip& operator=(const HokuyoScip&) = delete;

  std::optional<LaserScan> next(std::chrono::milliseconds timeout) override;
  // Same as next(), with the device timestamp.
  std::optional<HokuyoScan> next_scan(std::chrono::milliseconds timeout);
  LidarInfo info() const override;
  LidarStats stats() const override;

  HokuyoDeviceInfo device() const;
  const HokuyoOptions& options() const { return options_; }
  bool connected() const { return port_.is_open(); }
  // Sends QT (laser off, streaming stopped) and closes. next() then returns std::nullopt.
  void stop() noexcept;

 private:
  using Clock = std::chrono::steady_clock;

  void connect();  // open + handshake + start acquisition; throws
  void handshake();
  void start_acquisition();
  scip::Response transact(const std::string& command, Clock::time_point deadline);
  bool read_into_splitter(Clock::time_point deadline);  // false on timeout; throws SerialError
  std::optional<HokuyoScan> drain_frames();
  std::optional<HokuyoScan> handle_frame(scip::FrameSplitter::Frame frame);
  std::optional<HokuyoScan> to_scan(const scip::ScanData& data,
                                    std::chrono::system_clock::time_point received) const;
  void fault(const std::string& what);  // record, close, schedule reopen
  bool try_reopen(Clock::time_point deadline);
  void set_error(std::string what);
  void collect_resyncs();

  HokuyoOptions options_;
  SerialPort port_;
  scip::FrameSplitter splitter_;
  scip::ScanRequest request_;
  float time_increment_ = 0.0F;
  std::string scan_echo_;  // echo of the running MD/MS (or the GD/GS) command
  bool stopped_ = false;
  Clock::time_point last_rx_;
  bool stall_checked_ = false;
  Clock::time_point next_reopen_;
  std::chrono::milliseconds backoff_{0};

  mutable std::mutex mutex_;  // guards device_, info_, stats_ (read from other threads)
  HokuyoDeviceInfo device_;
  LidarInfo info_;
  LidarStats stats_;
};

}  // namespace sensornet::lidar

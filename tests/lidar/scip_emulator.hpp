#pragma once
// A Hokuyo URG speaking SCIP 2.0 on a pseudo-terminal, for tests (and sensor_node tests).
//
// The emulator owns a pty master and keeps `link` (a path chosen by the test, e.g. in a
// unique temp dir) a symlink to the current slave, so a driver opens it like /dev/ttyACM0.
// A thread answers SCIP2.0, VV, PP, II, BM, QT, RS, MD/MS and GD/GS like a URG-04LX-UG01.
//
// Scans: ranges come from the test's callback (mm, one value per step first..last). MD/MS
// scans are sent only when the test asks (emit_scans), so nothing depends on wall-clock
// time; the device timestamp is a simulated clock advancing 60000/SCAN ms per scan.
// Optionally (scan_period > 0) scans are free-running at a wall-clock period (demos).
//
// Conventions where the URG documents leave room:
//  - SCIP2.0 is answered with status "0E" (already in SCIP 2.0); unknown or refused
//    commands with "0E"; GD/GS with the laser off with "10".
//  - Clustering reports the smallest value >= 20 mm of each group, else the group's first.
//  - MS/GS (2-char) values above 4095 are clamped to 4095.
// The callback runs on the emulator thread with its lock held: it must not call back into
// the emulator.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "sensornet/lidar/scip_codec.hpp"

namespace sensornet::lidar::testing {

struct UrgModel {
  std::string model = "URG-04LX-UG01";
  int dmin = 20;
  int dmax = 5600;
  int ares = 1024;
  int amin = 44;
  int amax = 725;
  int afrt = 384;
  int scan_rpm = 600;
  std::string vendor = "Hokuyo Automatic Co.,Ltd.";
  std::string product = "SOKUIKI Sensor URG-04LX-UG01";
  std::string firmware = "3.4.03(17/Dec./2012)";
  std::string protocol = "SCIP 2.0";
  std::string serial = "H1234567";
};

struct EmulatorOptions {
  UrgModel model;
  bool crlf = false;                         // end lines with CR LF instead of LF
  std::vector<std::string> refuse;           // command names answered with status "0E" (e.g. "PP")
  bool silent = false;                       // never answer anything
  std::chrono::milliseconds scan_period{0};  // > 0: free-running scans at this period
  uint32_t start_time_ms = 0;                // device clock at power-up
};

class ScipEmulator {
 public:
  using RangeFn = std::function<std::vector<uint16_t>(int first_step, int last_step)>;

  // What the emulator has done so far (a consistent copy).
  struct Snapshot {
    bool plugged = false;
    bool laser_on = false;
    bool streaming = false;
    uint64_t scans_sent = 0;       // MD/MS scan frames written (faulty ones included)
    uint64_t streams_started = 0;  // MD/MS commands accepted
    uint64_t credits = 0;          // scans asked for and not yet sent
    uint64_t pending_bytes = 0;    // written by the emulator, not yet taken by the pty
    uint32_t device_time_ms = 0;
    std::vector<std::string> commands;  // every command line received, in order
  };

  // Creates the pty and the symlink `link` (its directory must exist). Throws on failure.
  ScipEmulator(std::filesystem::path link, RangeFn ranges, EmulatorOptions options = {});
  ~ScipEmulator();
  ScipEmulator(const ScipEmulator&) = delete;
  ScipEmulator& operator=(const ScipEmulator&) = delete;

  const std::filesystem::path& path() const { return link_; }
  const EmulatorOptions& options() const { return options_; }

  // Sends `n` more MD/MS scans as soon as a stream is running (asks persist until sent).
  void emit_scans(uint64_t n);

  // Faults, applied to the next scan frames written.
  void corrupt_next_data_lines(int n);     // wrong sum char on the next n data lines
  void truncate_next_frame();              // next scan frame cut mid-data, no terminator
  void inject_garbage(std::string bytes);  // written now, i.e. between two frames
  // Unplug: remove the symlink and close the pty (the driver's reads fail). Replug: a new
  // pty, the symlink re-pointed, device state reset (not streaming, laser off).
  void unplug();
  void replug();

  Snapshot snapshot() const;
  // Waits until pred(snapshot) holds; false after `timeout` (which only bounds a hang).
  bool wait_until(const std::function<bool(const Snapshot&)>& pred,
                  std::chrono::milliseconds timeout) const;

 private:
  struct Stream {
    std::string echo;  // the command line as received
    scip::ScanRequest request;
    bool unlimited = true;
    int remaining = 0;
  };

  void run();
  void open_pty();                               // lock held
  void close_pty();                              // lock held
  void handle_command(const std::string& line);  // lock held
  void reply(const std::string& echo, const std::string& status,
             const std::vector<std::string>& body = {});      // lock held
  std::vector<uint32_t> measure(const scip::ScanRequest& r);  // lock held
  void produce_scans();                                       // lock held
  void flush_output();                                        // lock held
  Snapshot snapshot_locked() const;
  void wake();

  std::filesystem::path link_;
  RangeFn ranges_;
  EmulatorOptions options_;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int master_fd_ = -1;
  int keeper_fd_ = -1;  // our own slave fd: the master never sees a hang-up between opens
  int wake_read_ = -1;
  int wake_write_ = -1;
  bool stop_ = false;
  bool unplug_requested_ = false;
  bool replug_requested_ = false;
  std::string open_error_;

  scip::LineSplitter input_;
  std::string output_;
  bool laser_on_ = false;
  std::optional<Stream> stream_;
  std::chrono::steady_clock::time_point next_free_scan_;
  uint64_t credits_ = 0;
  int corrupt_lines_ = 0;
  bool truncate_next_ = false;
  uint32_t device_time_ms_ = 0;
  uint64_t scans_sent_ = 0;
  uint64_t streams_started_ = 0;
  std::vector<std::string> commands_;

  std::thread thread_;
};

}  // namespace sensornet::lidar::testing

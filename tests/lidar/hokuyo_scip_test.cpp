// HokuyoScip against the SCIP 2.0 pty emulator. Timeouts here only bound a hang: every wait
// is on a condition (a scan, a counter, an emulator state), never on elapsed time.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "scip_emulator.hpp"
#include "sensornet/lidar/hokuyo_scip.hpp"
#include "sensornet/testing/temp_dir.hpp"

using namespace std::chrono_literals;
using sensornet::LaserScan;
using sensornet::lidar::AcquisitionMode;
using sensornet::lidar::HokuyoOptions;
using sensornet::lidar::HokuyoScip;
using sensornet::lidar::testing::EmulatorOptions;
using sensornet::lidar::testing::ScipEmulator;
using sensornet::testing::TempDir;

namespace {

constexpr auto kHang = 10s;  // generous bound: a healthy run never gets near it

// A world where every call (one per scan) moves the walls 10 mm further:
// step s of scan k is 1000 + 3 s + 10 k mm.
struct MovingWall {
  std::atomic<int> calls{0};
  ScipEmulator::RangeFn fn() {
    return [this](int first, int last) {
      const int k = calls.fetch_add(1);
      std::vector<uint16_t> out;
      for (int s = first; s <= last; ++s)
        out.push_back(static_cast<uint16_t>(1000 + 3 * s + 10 * k));
      return out;
    };
  }
};

float metres(int mm) { return static_cast<float>(mm) / 1000.0F; }
float step_angle(int step) {
  return static_cast<float>((step - 384) * 2.0 * std::numbers::pi / 1024.0);
}

HokuyoOptions options_for(const std::filesystem::path& device) {
  HokuyoOptions o;
  o.device = device.string();
  o.read_timeout = 3000ms;
  o.stall_timeout = 60s;  // tests that want stall handling lower it
  o.reopen_backoff = 20ms;
  o.reopen_backoff_max = 200ms;
  return o;
}

// Scan k of the moving wall over steps 44..725, cluster 1.
void expect_full_scan(const LaserScan& scan, int k) {
  ASSERT_EQ(scan.ranges.size(), 682U);  // steps 44..725 inclusive
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const int step = 44 + static_cast<int>(i);
    ASSERT_FLOAT_EQ(scan.ranges[i], metres(1000 + 3 * step + 10 * k)) << "beam " << i;
  }
  EXPECT_FLOAT_EQ(scan.angle_min, step_angle(44));
  EXPECT_FLOAT_EQ(scan.angle_increment, static_cast<float>(2.0 * std::numbers::pi / 1024.0));
}

class LidarHokuyo : public ::testing::Test {
 protected:
  TempDir dir{"sensornet-lidar"};
  std::filesystem::path link = dir.path() / "ttyACM-urg";
  MovingWall wall;
};

}  // namespace

TEST_F(LidarHokuyo, HandshakeReadsEmulatorParameters) {
  ScipEmulator emu(link, wall.fn());
  HokuyoScip lidar(options_for(link));

  const auto dev = lidar.device();
  EXPECT_EQ(dev.model, "URG-04LX-UG01");
  EXPECT_EQ(dev.dmin, 20);
  EXPECT_EQ(dev.dmax, 5600);
  EXPECT_EQ(dev.ares, 1024);
  EXPECT_EQ(dev.amin, 44);
  EXPECT_EQ(dev.amax, 725);
  EXPECT_EQ(dev.afrt, 384);
  EXPECT_EQ(dev.scan_rpm, 600);
  EXPECT_EQ(dev.vendor, "Hokuyo Automatic Co.,Ltd.");
  EXPECT_EQ(dev.protocol, "SCIP 2.0");
  EXPECT_EQ(dev.serial, "H1234567");
  const auto stat = std::find_if(dev.state.begin(), dev.state.end(),
                                 [](const auto& kv) { return kv.first == "STAT"; });
  ASSERT_NE(stat, dev.state.end());
  EXPECT_EQ(stat->second, "Sensor works well.");

  const auto info = lidar.info();
  EXPECT_EQ(info.model, "URG-04LX-UG01");
  EXPECT_EQ(info.serial, "H1234567");
  EXPECT_EQ(info.beams, 682U);
  EXPECT_FLOAT_EQ(info.angle_min, step_angle(44));  // (44 - 384) * 2π / 1024 = -2.0862 rad
  EXPECT_NEAR(info.angle_min, -2.08621, 1e-5);
  EXPECT_FLOAT_EQ(info.angle_increment, static_cast<float>(2.0 * std::numbers::pi / 1024.0));
  EXPECT_FLOAT_EQ(info.range_min, 0.02F);
  EXPECT_FLOAT_EQ(info.range_max, 5.6F);
  EXPECT_FLOAT_EQ(info.scan_time, 0.1F);

  // The constructor returns after the MD acknowledgement, so all commands were seen.
  EXPECT_EQ(emu.snapshot().commands,
            (std::vector<std::string>{"QT", "SCIP2.0", "VV", "PP", "II", "MD0044072501000"}));
  EXPECT_TRUE(emu.snapshot().streaming);
}

TEST_F(LidarHokuyo, ContinuousScansArriveWithExactRangesAndAngles) {
  ScipEmulator emu(link, wall.fn());
  HokuyoScip lidar(options_for(link));
  emu.emit_scans(3);
  for (int k = 0; k < 3; ++k) {
    const auto before = std::chrono::system_clock::now();
    auto scan = lidar.next_scan(kHang);
    ASSERT_TRUE(scan) << lidar.stats().last_error;
    expect_full_scan(scan->scan, k);
    EXPECT_EQ(scan->device_stamp_ms, static_cast<uint32_t>(100 * k));  // simulated clock
    EXPECT_EQ(scan->scan.header.frame_id, "laser");
    EXPECT_EQ(scan->scan.sensor_id, "H1234567");
    EXPECT_FLOAT_EQ(scan->scan.range_min, 0.02F);
    EXPECT_FLOAT_EQ(scan->scan.range_max, 5.6F);
    EXPECT_FLOAT_EQ(scan->scan.scan_time, 0.1F);
    EXPECT_FLOAT_EQ(scan->scan.time_increment, 0.1F / 1024.0F);
    // Stamp = receive time - half a scan (50 ms).
    const auto received_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(scan->received.time_since_epoch())
            .count();
    EXPECT_EQ(received_ns - scan->scan.header.stamp.nanoseconds(), 50'000'000);
    EXPECT_GE(scan->received, before - 1s);
  }
  const auto stats = lidar.stats();
  EXPECT_EQ(stats.scans, 3U);
  EXPECT_EQ(stats.bad_frames, 0U);
  EXPECT_EQ(stats.resyncs, 0U);
  EXPECT_EQ(stats.reopens, 0U);
  EXPECT_TRUE(stats.last_error.empty()) << stats.last_error;

  // Nothing more was asked of the emulator: a timeout, counted.
  EXPECT_FALSE(lidar.next(20ms));
  EXPECT_EQ(lidar.stats().timeouts, 1U);
}

TEST_F(LidarHokuyo, SubrangeAndClusterSetAnglesAndMinimumOfEachGroup) {
  ScipEmulator emu(link, [](int first, int last) {
    std::vector<uint16_t> out;
    for (int s = first; s <= last; ++s) out.push_back(static_cast<uint16_t>(1000 + s));
    return out;
  });
  auto opts = options_for(link);
  opts.start_step = 100;
  opts.end_step = 199;
  opts.cluster = 3;
  opts.sensor_id = "hall-east";
  opts.frame_id = "hall_east_laser";
  HokuyoScip lidar(opts);
  EXPECT_EQ(emu.snapshot().commands.back(), "MD0100019903000");
  EXPECT_EQ(lidar.info().beams, 34U);  // ceil(100 / 3)

  emu.emit_scans(1);
  auto scan = lidar.next(kHang);
  ASSERT_TRUE(scan) << lidar.stats().last_error;
  ASSERT_EQ(scan->ranges.size(), 34U);
  for (std::size_t i = 0; i < 34; ++i) {
    // The emulator reports the smallest value of steps 100+3i .. 102+3i: the first.
    EXPECT_FLOAT_EQ(scan->ranges[i], metres(1100 + 3 * static_cast<int>(i))) << i;
  }
  EXPECT_FLOAT_EQ(scan->angle_min, step_angle(100));
  EXPECT_FLOAT_EQ(scan->angle_increment, static_cast<float>(3 * 2.0 * std::numbers::pi / 1024.0));
  EXPECT_EQ(scan->sensor_id, "hall-east");
  EXPECT_EQ(scan->header.frame_id, "hall_east_laser");
}

TEST_F(LidarHokuyo, ErrorCodesBecomeInfinity) {
  // Steps 44..63 return the URG error codes 0..19, step 64 the smallest valid 20 mm.
  ScipEmulator emu(link, [](int first, int last) {
    std::vector<uint16_t> out;
    for (int s = first; s <= last; ++s) {
      out.push_back(static_cast<uint16_t>(s < 65 ? s - 44 : 3000));
    }
    return out;
  });
  HokuyoScip lidar(options_for(link));
  emu.emit_scans(1);
  auto scan = lidar.next(kHang);
  ASSERT_TRUE(scan) << lidar.stats().last_error;
  ASSERT_EQ(scan->ranges.size(), 682U);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_TRUE(std::isinf(scan->ranges[i]) && scan->ranges[i] > 0) << i << ": " << scan->ranges[i];
  }
  EXPECT_FLOAT_EQ(scan->ranges[20], 0.02F);
  for (std::size_t i = 21; i < scan->ranges.size(); ++i) ASSERT_FLOAT_EQ(scan->ranges[i], 3.0F);
}

TEST_F(LidarHokuyo, TwoCharEncodingUsesMs) {
  ScipEmulator emu(link, wall.fn());
  auto opts = options_for(link);
  opts.encoding = sensornet::lidar::scip::Encoding::kTwoChar;
  HokuyoScip lidar(opts);
  EXPECT_EQ(emu.snapshot().commands.back(), "MS0044072501000");
  emu.emit_scans(2);
  for (int k = 0; k < 2; ++k) {
    auto scan = lidar.next(kHang);
    ASSERT_TRUE(scan) << lidar.stats().last_error;
    expect_full_scan(*scan, k);  // all values < 4096 mm
  }
}

TEST_F(LidarHokuyo, SingleModeSendsGdPerScan) {
  ScipEmulator emu(link, wall.fn());
  auto opts = options_for(link);
  opts.mode = AcquisitionMode::kSingle;
  HokuyoScip lidar(opts);
  EXPECT_EQ(emu.snapshot().commands.back(), "BM");
  for (int k = 0; k < 3; ++k) {
    auto scan = lidar.next_scan(kHang);
    ASSERT_TRUE(scan) << lidar.stats().last_error;
    expect_full_scan(scan->scan, k);
    EXPECT_EQ(scan->device_stamp_ms, static_cast<uint32_t>(100 * k));
  }
  const auto commands = emu.snapshot().commands;
  EXPECT_EQ(std::count(commands.begin(), commands.end(), "GD0044072501"), 3);
  EXPECT_EQ(lidar.stats().scans, 3U);
}

TEST_F(LidarHokuyo, WrongSumIsCountedAndNextScanIsIntact) {
  ScipEmulator emu(link, wall.fn());
  HokuyoScip lidar(options_for(link));
  emu.emit_scans(1);
  auto first = lidar.next(kHang);
  ASSERT_TRUE(first);
  expect_full_scan(*first, 0);

  emu.corrupt_next_data_lines(1);
  emu.emit_scans(2);  // scan 1 has a bad sum, scan 2 is fine
  auto next = lidar.next(kHang);
  ASSERT_TRUE(next) << lidar.stats().last_error;
  expect_full_scan(*next, 2);
  const auto stats = lidar.stats();
  EXPECT_EQ(stats.bad_frames, 1U);
  EXPECT_EQ(stats.resyncs, 0U);
  EXPECT_EQ(stats.scans, 2U);
  EXPECT_NE(stats.last_error.find(link.string()), std::string::npos) << stats.last_error;
  EXPECT_NE(stats.last_error.find("sum"), std::string::npos) << stats.last_error;
}

TEST_F(LidarHokuyo, TruncatedFrameIsCountedAndNextScanIsIntact) {
  ScipEmulator emu(link, wall.fn());
  HokuyoScip lidar(options_for(link));
  emu.truncate_next_frame();
  emu.emit_scans(2);  // scan 0 cut in half, scan 1 right behind it
  auto scan = lidar.next(kHang);
  ASSERT_TRUE(scan) << lidar.stats().last_error;
  expect_full_scan(*scan, 1);
  const auto stats = lidar.stats();
  EXPECT_EQ(stats.bad_frames, 1U);
  EXPECT_EQ(stats.scans, 1U);
  EXPECT_NE(stats.last_error.find("truncated"), std::string::npos) << stats.last_error;
}

TEST_F(LidarHokuyo, GarbageBetweenFramesIsSkippedByResync) {
  ScipEmulator emu(link, wall.fn());
  HokuyoScip lidar(options_for(link));
  emu.emit_scans(1);
  ASSERT_TRUE(lidar.next(kHang));
  emu.inject_garbage(std::string(1, '\0') + "\x13garbage\r\n#$%&MD00");
  emu.emit_scans(1);
  auto scan = lidar.next(kHang);
  ASSERT_TRUE(scan) << lidar.stats().last_error;
  expect_full_scan(*scan, 1);
  const auto stats = lidar.stats();
  EXPECT_EQ(stats.resyncs, 1U);
  EXPECT_EQ(stats.bad_frames, 0U);
  EXPECT_EQ(stats.scans, 2U);
}

TEST_F(LidarHokuyo, CrLfLineEndingsAreAccepted) {
  EmulatorOptions eo;
  eo.crlf = true;
  ScipEmulator emu(link, wall.fn(), eo);
  HokuyoScip lidar(options_for(link));
  EXPECT_EQ(lidar.device().dmax, 5600);
  emu.emit_scans(2);
  for (int k = 0; k < 2; ++k) {
    auto scan = lidar.next(kHang);
    ASSERT_TRUE(scan) << lidar.stats().last_error;
    expect_full_scan(*scan, k);
  }
  EXPECT_EQ(lidar.stats().bad_frames, 0U);
}

TEST_F(LidarHokuyo, UnplugThenReplugReopensAndScansResume) {
  ScipEmulator emu(link, wall.fn());
  HokuyoScip lidar(options_for(link));
  emu.emit_scans(1);
  auto first = lidar.next(kHang);
  ASSERT_TRUE(first);
  expect_full_scan(*first, 0);

  emu.unplug();
  // The driver notices (read error / hang-up), then fails to reopen a missing path; next()
  // keeps returning nullopt without throwing.
  const auto bound = std::chrono::steady_clock::now() + kHang;
  while (lidar.connected() && std::chrono::steady_clock::now() < bound) {
    EXPECT_FALSE(lidar.next(20ms));
  }
  ASSERT_FALSE(lidar.connected());
  EXPECT_FALSE(lidar.next(20ms));
  auto stats = lidar.stats();
  EXPECT_EQ(stats.reopens, 0U);
  EXPECT_NE(stats.last_error.find(link.string()), std::string::npos) << stats.last_error;

  emu.replug();
  emu.emit_scans(1);  // sent once the driver has restarted MD
  auto resumed = lidar.next(kHang);
  ASSERT_TRUE(resumed) << lidar.stats().last_error;
  expect_full_scan(*resumed, 1);
  stats = lidar.stats();
  EXPECT_EQ(stats.reopens, 1U);
  EXPECT_EQ(stats.scans, 2U);
  EXPECT_EQ(stats.bad_frames, 0U);
  EXPECT_EQ(emu.snapshot().streams_started, 2U);  // handshake and MD repeated
}

TEST_F(LidarHokuyo, SilentStreamIsReopened) {
  ScipEmulator emu(link, wall.fn());
  auto opts = options_for(link);
  opts.stall_timeout = 50ms;
  HokuyoScip lidar(opts);
  // No scans are emitted: after two silent stall periods the driver reopens by itself.
  const auto bound = std::chrono::steady_clock::now() + kHang;
  while (lidar.stats().reopens == 0 && std::chrono::steady_clock::now() < bound) {
    EXPECT_FALSE(lidar.next(20ms));
  }
  EXPECT_GE(lidar.stats().reopens, 1U);
  EXPECT_NE(lidar.stats().last_error.find("no data"), std::string::npos)
      << lidar.stats().last_error;
  EXPECT_TRUE(emu.wait_until([](const auto& s) { return s.streams_started >= 2; }, kHang));
  // And it still works.
  emu.emit_scans(1);
  auto scan = lidar.next(kHang);
  ASSERT_TRUE(scan) << lidar.stats().last_error;
  EXPECT_EQ(scan->ranges.size(), 682U);
}

TEST_F(LidarHokuyo, MissingDeviceThrowsNamingThePath) {
  auto opts = options_for(dir.path() / "no-such-tty");
  try {
    HokuyoScip lidar(opts);
    FAIL() << "constructed without a device";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(opts.device), std::string::npos) << e.what();
  }
}

TEST_F(LidarHokuyo, RefusedHandshakeThrowsNamingThePath) {
  EmulatorOptions eo;
  eo.refuse = {"PP"};
  ScipEmulator emu(link, wall.fn(), eo);
  try {
    HokuyoScip lidar(options_for(link));
    FAIL() << "handshake accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(link.string()), std::string::npos) << what;
    EXPECT_NE(what.find("PP"), std::string::npos) << what;
  }
}

TEST_F(LidarHokuyo, SilentDeviceThrowsAfterReadTimeout) {
  EmulatorOptions eo;
  eo.silent = true;
  ScipEmulator emu(link, wall.fn(), eo);
  auto opts = options_for(link);
  opts.read_timeout = 100ms;
  try {
    HokuyoScip lidar(opts);
    FAIL() << "handshake accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(link.string()), std::string::npos) << what;
    EXPECT_NE(what.find("VV"), std::string::npos) << what;
  }
}

TEST_F(LidarHokuyo, StopSendsQtAndCloses) {
  ScipEmulator emu(link, wall.fn());
  {
    HokuyoScip lidar(options_for(link));
    emu.emit_scans(1);
    ASSERT_TRUE(lidar.next(kHang));
    lidar.stop();
    EXPECT_FALSE(lidar.connected());
    EXPECT_FALSE(lidar.next(10ms));
  }  // the destructor after stop() sends nothing more
  const auto s = emu.snapshot();
  EXPECT_EQ(s.commands.back(), "QT");
  EXPECT_EQ(std::count(s.commands.begin(), s.commands.end(), "QT"), 2);  // handshake + stop
  EXPECT_FALSE(s.streaming);
  EXPECT_FALSE(s.laser_on);

  // The destructor alone stops too.
  {
    HokuyoScip lidar(options_for(link));
    EXPECT_TRUE(emu.snapshot().streaming);
  }
  EXPECT_FALSE(emu.snapshot().streaming);
  EXPECT_EQ(emu.snapshot().commands.back(), "QT");
}

// The csm scan-matching protocol on real data (laserazosSM3: 778 FLASER scans, 361 beams
// over 180 degrees): every scan is matched against itself displaced by a random offset
// uniform in [-0.2, 0.2] m x [-0.2, 0.2] m x [-45, 45] deg; a trial succeeds when the
// result is within 1 mm and 0.001 rad of the offset. The published reference matcher
// (csm GPM then ICP) reached 99.99 % of 77,800 trials.
//
// 45 degrees is outside plain ICP's basin, so the protocol runs with the coarse rotation
// search on (IcpOptions::rotation_search, GPM-like orientation-histogram correlation).
//
// ctest runs a reduced version: every 10th scan x 10 trials (780 trials, seed 20260512).
// The full protocol (every scan x 100 trials) runs with SENSORNET_ICP_PROTOCOL_FULL=1:
//   SENSORNET_ICP_PROTOCOL_FULL=1 build/tests/registration/icp_test
//     --gtest_filter='IcpCsmProtocol.*'   (one line)

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include <zlib.h>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/registration/icp.hpp"
#include "sensornet/testing/csm_protocol.hpp"

namespace sensornet::registration {
namespace {

const std::filesystem::path kLog =
    std::filesystem::path(SENSORNET_DATA_DIR) / "icp" / "laserazosSM3.log.gz";

using testing::csm::scan_points;

// The csm redistribution ends its FLASER lines with "timestamp 0 laserazosSM3" (host last),
// which logs::CarmenReader rejects (logger_timestamp "laserazosSM3" is not a number). The
// lines are read here with zlib, their last two fields swapped into the CARMEN order
// "timestamp host logger_timestamp", and parsed by logs::parse_line.
std::vector<LaserScan> read_laserazos(const std::filesystem::path& path) {
  std::vector<LaserScan> scans;
  gzFile f = gzopen(path.c_str(), "rb");
  if (f == nullptr) return scans;
  std::string line;
  char buf[65536];
  while (gzgets(f, buf, sizeof buf) != nullptr) {
    line += buf;
    if (line.empty() || line.back() != '\n') continue;
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    const auto last = line.rfind(' ');
    const auto prev = last == std::string::npos ? last : line.rfind(' ', last - 1);
    if (prev != std::string::npos) {
      const std::string a = line.substr(prev + 1, last - prev - 1);
      const std::string b = line.substr(last + 1);
      line = line.substr(0, prev + 1) + b + " " + a;
    }
    const auto entry = logs::parse_line(line);
    if (entry && std::holds_alternative<logs::ScanRecord>(*entry)) {
      scans.push_back(std::get<logs::ScanRecord>(*entry).scan);
    }
    line.clear();
  }
  gzclose(f);
  return scans;
}

// Runs the protocol with `options`; returns the success rate in percent.
double run_protocol(const IcpOptions& options, const char* label) {
  const auto scans = read_laserazos(kLog);
  EXPECT_EQ(scans.size(), 778U);
  if (scans.empty()) return 0.0;
  EXPECT_EQ(scans.front().ranges.size(), 361U);

  const bool full = std::getenv("SENSORNET_ICP_PROTOCOL_FULL") != nullptr;
  const std::size_t stride = full ? 1 : 10;
  const int trials = full ? 100 : 10;

  std::mt19937 rng(20260512);
  std::uniform_real_distribution<double> ut(-0.2, 0.2);
  std::uniform_real_distribution<double> ur(-45.0 * M_PI / 180.0, 45.0 * M_PI / 180.0);

  std::size_t total = 0, ok = 0, converged = 0;
  double iterations = 0.0, seconds = 0.0, runs = 0.0;
  std::vector<std::string> failures;
  for (std::size_t s = 0; s < scans.size(); s += stride) {
    const auto target = scan_points(scans[s]);
    for (int t = 0; t < trials; ++t) {
      const Pose2D truth{ut(rng), ut(rng), ur(rng)};
      const Pose2D inv = geometry::inverse(truth);
      std::vector<Point2D> source;
      source.reserve(target.size());
      for (const auto& p : target) source.push_back(geometry::transform(inv, p));

      const auto t0 = std::chrono::steady_clock::now();
      const auto r = icp_point_to_line(source, target, {}, options);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

      const double et = std::hypot(r.pose.x - truth.x, r.pose.y - truth.y);
      const double er = std::abs(geometry::wrap_angle(r.pose.theta - truth.theta));
      ++total;
      iterations += r.iterations;
      runs += static_cast<double>(r.rotation_candidates);
      if (r.converged) ++converged;
      if (et < 1e-3 && er < 1e-3) {
        ++ok;
      } else if (failures.size() < 20) {
        char buf[300];
        std::snprintf(buf, sizeof buf,
                      "scan %zu trial %d: truth (%.3f %.3f %.1f deg) error %.4f m %.4f rad; "
                      "%d it, conv %d, rms %.2g, inliers %zu/%zu, degeneracy %.2g",
                      s, t, truth.x, truth.y, truth.theta * 180.0 / M_PI, et, er, r.iterations,
                      r.converged ? 1 : 0, r.rms_error, r.inliers, source.size(), r.degeneracy);
        failures.emplace_back(buf);
      }
    }
  }
  const double n = static_cast<double>(total);
  const double rate = 100.0 * static_cast<double>(ok) / n;
  std::printf(
      "csm protocol, %s (%s): %zu trials, success %.2f %% (%zu failed), converged %.2f %%, "
      "mean iterations %.2f (of the winning ICP run), mean ICP runs %.2f, "
      "mean time %.3f ms per registration\n",
      label, full ? "full" : "every 10th scan x 10", total, rate, total - ok,
      100.0 * static_cast<double>(converged) / n, iterations / n, runs / n, 1e3 * seconds / n);
  for (const auto& f : failures) std::printf("  failed: %s\n", f.c_str());
  return rate;
}

// The protocol's configuration: rotation search on; no trimming, since a scan matched
// against itself has no outliers to trim (trimming only drops good far points there).
// Measured on the reduced run: 100.00 % (780/780), mean 6.9 iterations of the winning
// ICP run, 4.0 ICP runs and 5-9 ms per registration (one core, -O2, shared machine).
// Full protocol, once (SENSORNET_ICP_PROTOCOL_FULL=1): 77,797 / 77,800 = 99.996 %
// (3 failures, all scan 291 near +35 deg: converged 0.35 m off along a weakly constrained
// direction, degeneracy 0.057), mean 6.74 iterations, 3.98 ICP runs, 4.9 ms per
// registration. The csm reference (GPM then ICP): 99.99 %, mostly 2-4 iterations.
TEST(IcpCsmProtocol, SelfMatchingWithRandomOffsets) {
  ASSERT_TRUE(std::filesystem::exists(kLog)) << "missing " << kLog;
  IcpOptions options;
  options.rotation_search.enabled = true;
  options.trim_fraction = 1.0;
  EXPECT_GE(run_protocol(options, "no trimming"), 99.0);
}

// The library defaults (90 % trimming in the coarse phase) plus the rotation search.
// Measured on the reduced run: 99.87 % (779/780; scan 550, a corridor-like scan).
TEST(IcpCsmProtocol, SelfMatchingWithDefaultTrimming) {
  ASSERT_TRUE(std::filesystem::exists(kLog)) << "missing " << kLog;
  IcpOptions options;
  options.rotation_search.enabled = true;
  EXPECT_GE(run_protocol(options, "default trimming"), 99.0);
}

}  // namespace
}  // namespace sensornet::registration

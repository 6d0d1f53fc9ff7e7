#pragma once
// The csm scan-matching protocol (laserazosSM3: 778 FLASER scans, 361 beams over 180
// degrees): every scan matched against itself displaced by a random offset uniform in
// [-0.2, 0.2] m x [-0.2, 0.2] m x [-45, 45] deg; a trial succeeds when the result is within
// 1 mm and 0.001 rad of the offset. Shared by the PCL backend test and
// sensornet-icp-bench so that every backend sees the same trials; the generator (seed,
// order: scans in order, per scan its trials, per trial x, y, theta) is the one of
// tests/registration/icp/icp_csm_protocol_test.cpp. Header-only; link sensornet_logs.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <random>
#include <vector>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/messages/common.hpp"

namespace sensornet::testing::csm {

inline constexpr std::uint32_t kSeed = 20260512;
inline constexpr double kMaxTranslation = 0.2;                                 // m
inline constexpr double kMaxRotation = 45.0 * 3.14159265358979323846 / 180.0;  // rad
inline constexpr double kTranslationTolerance = 1e-3;                          // m
inline constexpr double kRotationTolerance = 1e-3;                             // rad

inline std::filesystem::path log_path(const std::filesystem::path& shared_data) {
  return shared_data / "icp" / "laserazosSM3.log.gz";
}

// A scan's points in the laser frame (readings outside [range_min, range_max] dropped).
inline std::vector<Point2D> scan_points(const LaserScan& scan) {
  std::vector<Point2D> pts;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (!std::isfinite(r) || r <= 0.0F || r < scan.range_min || r > scan.range_max) continue;
    const double a = static_cast<double>(scan.angle_min) +
                     static_cast<double>(i) * static_cast<double>(scan.angle_increment);
    pts.push_back({static_cast<double>(r) * std::cos(a), static_cast<double>(r) * std::sin(a)});
  }
  return pts;
}

// Every scan's points.
inline std::vector<std::vector<Point2D>> read_scans(const std::filesystem::path& log) {
  std::vector<std::vector<Point2D>> out;
  for (const auto& record : logs::read_log(log).scans) out.push_back(scan_points(record.scan));
  return out;
}

struct Trial {
  std::size_t scan = 0;
  int index = 0;  // within the scan
  Pose2D truth;   // source -> target
};

// Every stride-th scan (0, stride, ...) below scans, trials_per_scan trials each.
inline std::vector<Trial> make_trials(std::size_t scans, std::size_t stride, int trials_per_scan,
                                      std::uint32_t seed = kSeed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ut(-kMaxTranslation, kMaxTranslation);
  std::uniform_real_distribution<double> ur(-kMaxRotation, kMaxRotation);
  std::vector<Trial> out;
  for (std::size_t s = 0; s < scans; s += stride) {
    for (int t = 0; t < trials_per_scan; ++t) {
      Trial trial{s, t, {}};
      trial.truth.x = ut(rng);
      trial.truth.y = ut(rng);
      trial.truth.theta = ur(rng);
      out.push_back(trial);
    }
  }
  return out;
}

// The source of a trial: the target moved by the inverse of the offset, so that
// transform(truth, source[i]) == target[i].
inline std::vector<Point2D> displaced(const std::vector<Point2D>& target, const Pose2D& truth) {
  const Pose2D inv = geometry::inverse(truth);
  std::vector<Point2D> source;
  source.reserve(target.size());
  for (const auto& p : target) source.push_back(geometry::transform(inv, p));
  return source;
}

struct Error {
  double translation = 0.0;  // m
  double rotation = 0.0;     // rad, absolute
  bool success() const {
    return translation < kTranslationTolerance && rotation < kRotationTolerance;
  }
};

inline Error error(const Pose2D& estimate, const Pose2D& truth) {
  return {std::hypot(estimate.x - truth.x, estimate.y - truth.y),
          std::abs(geometry::wrap_angle(estimate.theta - truth.theta))};
}

}  // namespace sensornet::testing::csm

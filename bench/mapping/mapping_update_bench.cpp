// Local map update per scan: one URG-04LX scan (683 beams over 240 deg, 2 pi / 1024
// apart) inserted into a 50 mm grid around the sensor, 5 m cutoff, ranges computed
// analytically for an 8 m x 6.5 m room seen from inside (1 % Gaussian range noise).
//
//   BM_InsertScan            the library: exact traversal, int16 log-odds, once per scan
//   BM_InsertScanPerBeam     the library with once_per_scan off (each beam on its own)
//   BM_ExactTraversalFloat   per-beam variant with float log-odds cells (same traversal and
//                            beam directions): isolates the int16-vs-float storage choice
//   BM_NaiveStepSampling     the previous approach: per-beam sin/cos, sample the ray every
//                            half cell, floor each sample, float log-odds (baseline)
//
// After the run it prints, per variant, "per-scan X us = Y % of the 100 ms period" and the
// speed-up against the baseline, from thread CPU time (the counters pct_of_100ms and
// scans_per_s use the same). Single-threaded: the figures are for one core.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "sensornet/mapping/inverse_sensor_model.hpp"
#include "sensornet/mapping/ray_traversal.hpp"

namespace {

using namespace sensornet;
using namespace sensornet::mapping;

constexpr double kRoomW = 8.0;
constexpr double kRoomH = 6.5;
constexpr double kRes = 0.05;
constexpr double kCutoff = 5.0;
constexpr double kScanPeriodUs = 100'000.0;  // URG-04LX: 10 scans/s
const Pose2D kSensor{2.7, 2.1, 0.4};

LaserScan room_scan() {
  LaserScan scan;
  scan.angle_increment = static_cast<float>(2.0 * std::numbers::pi / 1024.0);
  scan.angle_min = -341.0F * scan.angle_increment;
  scan.range_min = 0.02F;
  scan.range_max = 5.6F;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int i = 0; i < 683; ++i) {
    const double a = kSensor.theta + double{scan.angle_min} + i * double{scan.angle_increment};
    const double dx = std::cos(a);
    const double dy = std::sin(a);
    double t = std::numeric_limits<double>::infinity();
    if (dx > 0) t = std::min(t, (kRoomW - kSensor.x) / dx);
    if (dx < 0) t = std::min(t, -kSensor.x / dx);
    if (dy > 0) t = std::min(t, (kRoomH - kSensor.y) / dy);
    if (dy < 0) t = std::min(t, -kSensor.y / dy);
    t += 0.01 * t * noise(rng);
    scan.ranges.push_back(t > 5.6 ? std::numeric_limits<float>::infinity() : static_cast<float>(t));
  }
  return scan;
}

// Local map: the 5 m cutoff disc around the sensor plus a margin (10.4 m square).
GridGeometry local_geometry() {
  return GridGeometry(kRes, {kSensor.x - 5.2, kSensor.y - 5.2, 0.0}, 208, 208);
}

std::map<std::string, double>& per_scan_us() {
  static std::map<std::string, double> m;
  return m;
}

void report(benchmark::State& state, const std::string& name, double seconds, std::size_t cells) {
  const double us = seconds * 1e6 / static_cast<double>(state.iterations());
  per_scan_us()[name] = us;
  state.counters["scans_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["pct_of_100ms"] = 100.0 * us / kScanPeriodUs;
  state.counters["cells_per_scan"] = static_cast<double>(cells);
}

// Thread CPU time: the machine may be shared, and "one core" is what the budget is about.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

template <typename Body>
void run(benchmark::State& state, const std::string& name, Body&& body) {
  std::size_t cells = 0;
  const double t0 = thread_cpu_seconds();
  for (auto _ : state) {
    cells = body();
    benchmark::DoNotOptimize(cells);
  }
  report(state, name, thread_cpu_seconds() - t0, cells);
}

void BM_InsertScan(benchmark::State& state) {
  const LaserScan scan = room_scan();
  LogOddsGrid grid(local_geometry());
  ScanInsertOptions opt;
  opt.range_cutoff = kCutoff;
  run(state, "library (once per scan)",
      [&] { return insert_scan(grid, scan, kSensor, opt).cells_updated; });
}
BENCHMARK(BM_InsertScan)->Unit(benchmark::kMicrosecond);

void BM_InsertScanPerBeam(benchmark::State& state) {
  const LaserScan scan = room_scan();
  LogOddsGrid grid(local_geometry());
  ScanInsertOptions opt;
  opt.range_cutoff = kCutoff;
  opt.once_per_scan = false;
  run(state, "library (per beam)",
      [&] { return insert_scan(grid, scan, kSensor, opt).cells_updated; });
}
BENCHMARK(BM_InsertScanPerBeam)->Unit(benchmark::kMicrosecond);

// Float log-odds grid shared by the two comparison variants.
struct FloatGrid {
  explicit FloatGrid(const GridGeometry& g) : geo(g), lo(g.size(), 0.0F), seen(g.size(), 0) {}
  GridGeometry geo;
  std::vector<float> lo;
  std::vector<uint8_t> seen;
  float hit = static_cast<float>(std::log(0.7 / 0.3));
  float miss = static_cast<float>(std::log(0.4 / 0.6));
  float lo_min = static_cast<float>(std::log(0.12 / 0.88));
  float lo_max = static_cast<float>(std::log(0.97 / 0.03));
  void add(std::size_t i, float d) {
    lo[i] = std::clamp(lo[i] + d, lo_min, lo_max);
    seen[i] = 1;
  }
};

double beam_length(float r) {
  // Same classification as the library for this scan: inf / beyond cutoff -> clear to 4 m.
  return std::isfinite(r) && double{r} < kCutoff ? double{r} : -4.0;
}

void BM_ExactTraversalFloat(benchmark::State& state) {
  const LaserScan scan = room_scan();
  FloatGrid grid(local_geometry());
  run(state, "exact traversal, float cells", [&] {
    std::size_t cells = 0;
    const Point2D s = grid.geo.world_to_grid({kSensor.x, kSensor.y});
    // Same unit-vector rotation per beam as the library, so only the cell type differs.
    const double first = kSensor.theta + double{scan.angle_min};
    double c = std::cos(first);
    double sn = std::sin(first);
    const double ci = std::cos(double{scan.angle_increment});
    const double si = std::sin(double{scan.angle_increment});
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      const double dir_x = c;
      const double dir_y = sn;
      c = dir_x * ci - dir_y * si;
      sn = dir_y * ci + dir_x * si;
      const double len = beam_length(scan.ranges[i]);
      const double cells_len = std::abs(len) / kRes;
      SegmentTraversal t(s, {s.x + dir_x * cells_len, s.y + dir_y * cells_len});
      for (;;) {
        const bool last = t.at_end();
        if (grid.geo.contains(t.cell())) {
          grid.add(grid.geo.index(t.cell()), last && len > 0 ? grid.hit : grid.miss);
          ++cells;
        }
        if (last) break;
        t.advance();
      }
    }
    return cells;
  });
}
BENCHMARK(BM_ExactTraversalFloat)->Unit(benchmark::kMicrosecond);

void BM_NaiveStepSampling(benchmark::State& state) {
  const LaserScan scan = room_scan();
  FloatGrid grid(local_geometry());
  run(state, "baseline: float step sampling", [&] {
    std::size_t cells = 0;
    const double step = kRes / 2;  // half a cell: still clips corners now and then
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      const double a = kSensor.theta + double{scan.angle_min} +
                       static_cast<double>(i) * double{scan.angle_increment};
      const double len = beam_length(scan.ranges[i]);
      const double dx = std::cos(a);
      const double dy = std::sin(a);
      const CellIndex hit_cell =
          grid.geo.world_to_cell({kSensor.x + dx * std::abs(len), kSensor.y + dy * std::abs(len)});
      CellIndex prev{std::numeric_limits<int>::min(), 0};
      const int n = static_cast<int>(std::abs(len) / step);
      for (int k = 0; k <= n; ++k) {
        const double d = k * step;
        const CellIndex c = grid.geo.world_to_cell({kSensor.x + dx * d, kSensor.y + dy * d});
        if (c == prev || (len > 0 && c == hit_cell)) continue;
        prev = c;
        if (grid.geo.contains(c)) {
          grid.add(grid.geo.index(c), grid.miss);
          ++cells;
        }
      }
      if (len > 0 && grid.geo.contains(hit_cell)) {
        grid.add(grid.geo.index(hit_cell), grid.hit);
        ++cells;
      }
    }
    return cells;
  });
}
BENCHMARK(BM_NaiveStepSampling)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const auto& m = per_scan_us();
  const auto base = m.find("baseline: float step sampling");
  for (const auto& [name, us] : m) {
    std::printf("%-32s per-scan %8.1f us = %6.3f %% of the 100 ms period", name.c_str(), us,
                100.0 * us / kScanPeriodUs);
    if (base != m.end() && us > 0.0) std::printf("  (%.2fx vs baseline)", base->second / us);
    std::printf("\n");
  }
  return 0;
}

// Global search with no initial guess (GlobalSearcher, Olson 2009 / Hess et al. 2016):
// simulated URG-04LX local maps (30 scans) at 20 poses of the Intel trajectory searched
// over the whole Intel map and all headings -- the case of
// tests/registration/global/global_search_test.cpp -- plus the featureless corridor,
// which must come out ambiguous.
//
// Variants, run interleaved (round r runs every pose with each variant in turn, so that
// the load of a shared machine hits them alike):
//   previous path  partitions = 1, threads = 1: the answers of the search before the
//                  partitions existed, one core (with this build's faster scoring; the
//                  build before it is compared by running both binaries, see
//                  docs/benchmarks.md)
//   threads = 1    the default options (2 heading partitions) on one thread
//   threads = 0    the default options: the partitions on hardware_concurrency threads
// The last two must give bit-identical answers (checked; exit status 1 otherwise).
// It prints per variant the median ms per search over every (round, pose), the median of
// the per-round means, the speed-up of the medians against the baseline, and the
// accuracy (within 0.1 m / 2 deg, error range, unambiguous count, corridor ratio); and
// a digest of the answers (to compare builds).
//
//   build/bench/registration/sensornet-global-search-bench [--rounds 5] [--quick]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bench_stats.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/registration/global_search.hpp"
#include "sensornet/sensor_node/local_mapper.hpp"
#include "sensornet/sim/simulated_lidar.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace {

using namespace sensornet;
using namespace sensornet::registration;

constexpr double kDeg = M_PI / 180.0;

std::vector<Pose2D> trajectory_poses(const std::string& log, std::size_t count) {
  std::vector<Pose2D> all;
  logs::CarmenReader reader(log);
  while (auto r = reader.next_scan()) all.push_back(r->pose);
  std::vector<Pose2D> out;
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(all[(2 * i + 1) * all.size() / (2 * count)]);
  return out;
}

OccupancyGrid local_map(const OccupancyGrid& world_grid, const Pose2D& pose, uint64_t seed) {
  auto world = std::make_shared<sim::World>(world_grid);
  sim::SimulatedLidar lidar(world, sim::DeviceModel::urg_04lx_ug01(), seed, {.sensor_id = "s"});
  sensor_node::LocalMapperOptions o;
  o.sensor_id = "s";
  sensor_node::LocalMapper mapper(o);
  for (int i = 0; i < 30; ++i)
    mapper.process(lidar.scan_at(pose, Time::from_seconds(100 + 0.1 * i)));
  return mapper.map_message(Time{});
}

// The test's corridor: 30 m x 2 m, no doors.
OccupancyGrid corridor_world() {
  OccupancyGrid g;
  g.resolution = 0.05;
  g.width = 700;
  g.height = 100;
  g.origin = {0.0, 0.0, 0.0};
  g.data.assign(std::size_t{g.width} * g.height, OccupancyGrid::kUnknown);
  for (uint32_t y = 40; y <= 80; ++y)
    for (uint32_t x = 50; x < 650; ++x)
      g.data[std::size_t{y} * g.width + x] =
          y <= 41 || y >= 79 ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
  return g;
}

using bench::cpu_seconds;
using bench::median;

struct Variant {
  std::string name;
  GlobalSearchOptions options;
  std::unique_ptr<GlobalSearcher> searcher;
  std::unique_ptr<GlobalSearcher> corridor;
  std::vector<double> ms;          // every search, wall clock
  std::vector<double> cpu_ms;      // every search, CPU time of the process (all threads)
  std::vector<double> round_mean;  // per round
  std::vector<GlobalSearchResult> last;
  GlobalSearchResult corridor_result;
  std::size_t nodes = 0;
};

// FNV-1a over the answers' bits: compares runs of different builds.
uint64_t digest(const std::vector<GlobalSearchResult>& rs) {
  uint64_t h = 1469598103934665603ULL;
  auto mix = [&](double v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ULL;
  };
  for (const GlobalSearchResult& r : rs) {
    mix(r.found ? 1.0 : 0.0);
    mix(r.pose.x), mix(r.pose.y), mix(r.pose.theta), mix(r.score);
    mix(r.has_second ? 1.0 : 0.0);
    mix(r.second_pose.x), mix(r.second_pose.y), mix(r.second_pose.theta), mix(r.second_score);
  }
  return h;
}

bool same(const GlobalSearchResult& a, const GlobalSearchResult& b) {
  return a.found == b.found && a.pose.x == b.pose.x && a.pose.y == b.pose.y &&
         a.pose.theta == b.pose.theta && a.score == b.score && a.has_second == b.has_second &&
         a.second_pose.x == b.second_pose.x && a.second_pose.y == b.second_pose.y &&
         a.second_pose.theta == b.second_pose.theta && a.second_score == b.second_score;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"global search with no guess: ms per search, speed-up, accuracy"};
  int rounds = 5;
  bool quick = false;
  std::string data = SENSORNET_DATA_DIR;
  app.add_option("--rounds", rounds, "rounds over the 20 poses (median over all searches)");
  app.add_flag("--quick", quick, "2 poses, 1 round (keeps the bench building and running)");
  app.add_option("--data", data, "the data directory (default: the repository's data/)");
  CLI11_PARSE(app, argc, argv);
  const std::string log = data + "/carmen/intel-corrected.log.gz";

  const OccupancyGrid intel = worlds::map_carmen_log(log);
  const std::vector<Pose2D> poses = trajectory_poses(log, 20);
  const std::size_t count = quick ? 2 : poses.size();
  if (quick) rounds = 1;
  std::vector<OccupancyGrid> maps;
  for (std::size_t i = 0; i < count; ++i) maps.push_back(local_map(intel, poses[i], 11 + i));
  const OccupancyGrid corridor = corridor_world();
  const OccupancyGrid corridor_map = local_map(corridor, {17.5, 3.0, 0.0}, 5);

  std::vector<Variant> variants;
  GlobalSearchOptions previous;  // the baseline: one partition, one thread
  previous.partitions = 1;
  previous.threads = 1;
  GlobalSearchOptions one = {};
  one.threads = 1;
  variants.push_back(
      {"previous path (1 partition, 1 thread)", previous, {}, {}, {}, {}, {}, {}, {}, 0});
  variants.push_back({"default, threads = 1", one, {}, {}, {}, {}, {}, {}, {}, 0});
  variants.push_back({"default (threads = 0)", {}, {}, {}, {}, {}, {}, {}, {}, 0});
  for (Variant& v : variants) {
    v.searcher = std::make_unique<GlobalSearcher>(intel, v.options);
    v.corridor = std::make_unique<GlobalSearcher>(corridor, v.options);
    v.last.resize(count);
  }
  std::printf("Intel %ux%u cells at %.2f m, %zu poses, %d rounds, %u hardware threads\n",
              intel.width, intel.height, intel.resolution, count, rounds,
              std::thread::hardware_concurrency());

  for (int r = 0; r < rounds; ++r) {
    for (Variant& v : variants) v.round_mean.push_back(0.0);
    for (std::size_t i = 0; i < count; ++i) {
      for (Variant& v : variants) {
        const double c0 = cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        GlobalSearchResult res = v.searcher->search(maps[i]);
        const double ms =
            1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        v.cpu_ms.push_back(1e3 * (cpu_seconds() - c0));
        v.ms.push_back(ms);
        v.round_mean.back() += ms / static_cast<double>(count);
        if (r == 0) v.nodes += res.stats.nodes_scored;
        v.last[i] = std::move(res);
      }
    }
  }
  for (Variant& v : variants) v.corridor_result = v.corridor->search(corridor_map);

  const double base = median(variants.front().ms);
  bool identical = true;
  std::printf(
      "| variant | median ms/search | median of round means | speed-up | median CPU ms/search | "
      "nodes scored/search | "
      "correct | error m | max err deg | unambiguous | corridor second/best | answers digest |\n");
  for (const Variant& v : variants) {
    int good = 0, clear = 0;
    double emin = 1e9, emax = 0.0, amax = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
      const GlobalSearchResult& res = v.last[i];
      const double e = std::hypot(res.pose.x - poses[i].x, res.pose.y - poses[i].y);
      const double a = std::abs(geometry::wrap_angle(res.pose.theta - poses[i].theta)) / kDeg;
      const bool ok = res.found && e <= 0.1 && a <= 2.0;
      good += ok;
      clear += ok && (res.has_second ? res.second_score < 0.85 * res.score : res.found);
      emin = std::min(emin, e);
      emax = std::max(emax, e);
      amax = std::max(amax, a);
      if (&v != &variants.front()) identical = identical && same(res, variants[1].last[i]);
    }
    // (the previous path has other partitions, so may have other answers)
    if (&v != &variants.front())
      identical = identical && same(v.corridor_result, variants[1].corridor_result);
    const GlobalSearchResult& c = v.corridor_result;
    std::vector<GlobalSearchResult> all = v.last;
    all.push_back(c);
    std::printf(
        "| %s | %.1f | %.1f | %.2fx | %.1f | %zu | %d/%zu | %.3f-%.3f | %.2f | %d | %.3f%s | "
        "%016llx "
        "|\n",
        v.name.c_str(), median(v.ms), median(v.round_mean), base / median(v.ms), median(v.cpu_ms),
        v.nodes / count, good, count, emin, emax, amax, clear,
        c.score > 0 ? c.second_score / c.score : 0.0,
        c.has_second && c.second_score >= 0.95 * c.score ? " (ambiguous)" : " (NOT)",
        static_cast<unsigned long long>(digest(all)));
  }
  std::printf("default answers bit-identical for threads = 1 and %u: %s\n",
              std::thread::hardware_concurrency(), identical ? "yes" : "NO");
  return identical ? 0 : 1;
}

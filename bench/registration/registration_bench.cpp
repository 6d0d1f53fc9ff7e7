// Whole registration of one sensor (the target: global search + ICP <= 20 ms on
// the 2-core target machine): fusion::Registrar::register_map_in(local_map, nullopt,
// &median) exactly as FusionCore calls it for a sensor with no guess.
//
// N simulated URG-04LX sensors (default 20) stand at poses of the Intel trajectory (spread
// over the log like tests/support/intel_sensor_fixtures.hpp's trajectory_poses; seed + i seeds
// sensor i's noise). Each builds its local map from 30 scans (sensor_node's LocalMapper,
// 0.1 s apart) and a ScanMedian from the next 40 scans (0.5 s apart, the median's
// min_interval). One Registrar per backend is built once from the Intel ground-truth map
// (its precomputation is timed and reported separately) and registers every sensor
// with no guess (the whole map, every heading).
//
// Variants, interleaved (round r runs every sensor with each variant in turn, so the load
// of a shared machine hits them alike):
//   search only  the Registrar's global search alone (a GlobalSearcher with the same
//                options on the same map and points): no ICP, no refinement, no gate
//                beyond the search's own checks (score, ambiguity)
//   ours         the default: our point-to-line ICP, then the likelihood-field refinement
//   pcl_icp      PCL's ICP as the ICP stage (builds with PCL only)
//   pcl_gicp     PCL's GICP as the ICP stage (builds with PCL only)
// Per sensor the median over --rounds is kept; the table gives median / mean / p95 / max
// over the sensors of those, in wall-clock and CPU time (CLOCK_PROCESS_CPUTIME_ID: the
// search runs its heading partitions on 2 threads, so a thread clock would miss half),
// the medians of RegistrationResult::search_seconds and icp_seconds (ICP + refinement),
// the ratio of the median to the 20 ms target and to ours; and the accuracy against the
// true poses of the accepted sensors. Progress on stderr, the table on stdout.
//
//   build/bench/registration/sensornet-registration-bench [--sensors 20] [--rounds 3] [--quick]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bench_stats.hpp"
#include "sensornet/fusion/field_refinement.hpp"
#include "sensornet/fusion/registration_pipeline.hpp"
#include "sensornet/fusion/scan_median.hpp"
#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/registration/global_search.hpp"
#include "sensornet/sensor_node/local_mapper.hpp"
#include "sensornet/sim/simulated_lidar.hpp"
#include "sensornet/version.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace {

using namespace sensornet;
using namespace sensornet::fusion;

constexpr double kDeg = M_PI / 180.0;
constexpr double kTargetMs = 20.0;

std::vector<Pose2D> trajectory_poses(const std::string& log, std::size_t count) {
  std::vector<Pose2D> all;
  logs::CarmenReader reader(log);
  while (auto r = reader.next_scan()) all.push_back(r->pose);
  std::vector<Pose2D> out;
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(all[(2 * i + 1) * all.size() / (2 * count)]);
  return out;
}

struct Sensor {
  Pose2D truth;
  OccupancyGrid map;
  std::vector<Point2D> median;
};

Sensor make_sensor(const std::shared_ptr<sim::World>& world, const Pose2D& pose, uint64_t seed) {
  sim::SimulatedLidar lidar(world, sim::DeviceModel::urg_04lx_ug01(), seed, {.sensor_id = "s"});
  sensor_node::LocalMapperOptions o;
  o.sensor_id = "s";
  sensor_node::LocalMapper mapper(o);
  for (int i = 0; i < 30; ++i)
    mapper.process(lidar.scan_at(pose, Time::from_seconds(100.0 + 0.1 * i)));
  ScanMedian median;  // defaults: FusionCore's (40 scans at least 0.5 s apart)
  for (int i = 0; i < 40; ++i) median.add(lidar.scan_at(pose, Time::from_seconds(103.0 + 0.5 * i)));
  if (median.scans() != 40) throw std::runtime_error("scan median kept fewer than 40 scans");
  return {pose, mapper.map_message(Time{}), median.points()};
}

using bench::cpu_seconds;
using bench::median;
double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double p95(std::vector<double> v) {  // nearest rank
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}
double max_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

struct Variant {
  std::string name;
  std::optional<IcpBackend> backend;  // nullopt: search only
  std::unique_ptr<Registrar> registrar;
  std::unique_ptr<registration::GlobalSearcher> searcher;
  double precompute_wall = 0.0, precompute_cpu = 0.0;
  // [sensor][round]
  std::vector<std::vector<double>> wall, cpu, search, icp;
  std::vector<bool> accepted;  // last round
  std::vector<Pose2D> pose;    // last round
  std::vector<std::string> detail;
  int unstable = 0;  // sensors whose answer changed between rounds
};

std::string stats(const std::vector<double>& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.1f / %.1f / %.1f / %.1f", median(v), mean(v), p95(v),
                max_of(v));
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"whole registration of one sensor (global search + ICP + refinement) vs 20 ms"};
  app.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::size_t sensors = 20;
  int rounds = 3;
  uint64_t seed = 41;
  bool quick = false;
  std::string data = SENSORNET_DATA_DIR;
  app.add_option("--sensors", sensors, "simulated sensors at Intel trajectory poses")
      ->check(CLI::PositiveNumber);
  app.add_option("--rounds", rounds, "rounds over the sensors (median per sensor)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "sensor i's lidar noise is seeded with seed + i");
  app.add_flag("--quick", quick, "3 sensors, 1 round (keeps the bench building and running)");
  app.add_option("--data", data, "the data directory (default: the repository's data/)");
  CLI11_PARSE(app, argc, argv);
  if (quick) sensors = 3, rounds = 1;
  const std::string log = data + "/carmen/intel-corrected.log.gz";

  std::fprintf(stderr, "building the Intel map and %zu sensors...\n", sensors);
  const OccupancyGrid intel = worlds::map_carmen_log(log);
  const auto world = std::make_shared<sim::World>(intel);
  const std::vector<Pose2D> poses = trajectory_poses(log, sensors);
  std::vector<Sensor> fleet;
  for (std::size_t i = 0; i < sensors; ++i) fleet.push_back(make_sensor(world, poses[i], seed + i));

  std::vector<Variant> variants;
  variants.emplace_back().name = "search only";
  for (IcpBackend b : {IcpBackend::kOurs, IcpBackend::kPclIcp, IcpBackend::kPclGicp}) {
    if (!icp_backend_available(b)) {
      std::fprintf(stderr, "backend %s not available in this build (no PCL): skipped\n",
                   std::string(to_string(b)).c_str());
      continue;
    }
    Variant& v = variants.emplace_back();
    v.name = std::string(to_string(b));
    v.backend = b;
  }
  const RegistrationOptions defaults;
  for (Variant& v : variants) {
    std::fprintf(stderr, "precomputing for %s...\n", v.name.c_str());
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    if (v.backend) {
      RegistrationOptions o;
      o.icp_backend = *v.backend;
      v.registrar = std::make_unique<Registrar>(intel, o);
    } else {
      v.searcher = std::make_unique<registration::GlobalSearcher>(intel, defaults.search);
    }
    v.precompute_wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    v.precompute_cpu = cpu_seconds() - c0;
    for (auto* series : {&v.wall, &v.cpu, &v.search, &v.icp}) series->resize(sensors);
    v.accepted.resize(sensors);
    v.pose.resize(sensors);
    v.detail.resize(sensors);
  }

  const int occupied = defaults.search.occupied_threshold;
  const QualityThresholds& gate = defaults.gate;
  for (int r = 0; r < rounds; ++r) {
    for (std::size_t i = 0; i < sensors; ++i) {
      std::fprintf(stderr, "round %d/%d sensor %zu/%zu:", r + 1, rounds, i + 1, sensors);
      const Sensor& s = fleet[i];
      for (Variant& v : variants) {
        bool accepted = false;
        Pose2D pose;
        std::string detail;
        double search_s = 0.0, icp_s = 0.0;
        const double c0 = cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        if (v.registrar) {
          const RegistrationResult res =
              v.registrar->register_map_in(s.map, std::nullopt, &s.median);
          accepted = res.accepted;
          pose = res.pose;
          detail = res.accepted ? "" : res.detail;
          search_s = res.search_seconds;
          icp_s = res.icp_seconds;
        } else {
          // What register_map_in does before its search: the local map's occupied cells.
          const registration::GlobalSearchResult res =
              v.searcher->search(registration::occupied_points(s.map, occupied), std::nullopt);
          accepted = res.found && res.score >= gate.min_search_score &&
                     !(res.has_second && res.second_score >= gate.max_ambiguity * res.score);
          pose = res.pose;
          detail = accepted ? "" : "search rejected";
          search_s = res.stats.seconds;
        }
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double cpu = cpu_seconds() - c0;
        v.wall[i].push_back(1e3 * wall);
        v.cpu[i].push_back(1e3 * cpu);
        v.search[i].push_back(1e3 * search_s);
        v.icp[i].push_back(1e3 * icp_s);
        if (r > 0 && (accepted != v.accepted[i] || pose.x != v.pose[i].x || pose.y != v.pose[i].y ||
                      pose.theta != v.pose[i].theta))
          ++v.unstable;
        v.accepted[i] = accepted;
        v.pose[i] = pose;
        v.detail[i] = detail;
        std::fprintf(stderr, " %s %.1f ms%s", v.name.c_str(), 1e3 * wall, accepted ? "" : " (rej)");
      }
      std::fprintf(stderr, "\n");
    }
  }

  // Per-sensor medians over rounds.
  auto per_sensor = [](const std::vector<std::vector<double>>& series) {
    std::vector<double> out;
    for (const auto& rs : series) out.push_back(median(rs));
    return out;
  };
  const Variant* ours = nullptr;
  for (const Variant& v : variants)
    if (v.backend == IcpBackend::kOurs) ours = &v;
  const double ours_wall = ours ? median(per_sensor(ours->wall)) : 0.0;
  const double ours_cpu = ours ? median(per_sensor(ours->cpu)) : 0.0;

  std::printf(
      "Intel %ux%u cells at %.2f m, %zu sensors (URG-04LX, local map 30 scans, median "
      "of 40), %d rounds, %u hardware threads, no guess\n",
      intel.width, intel.height, intel.resolution, sensors, rounds,
      std::thread::hardware_concurrency());
  std::printf("precomputation (once per robot map):");
  for (const Variant& v : variants)
    std::printf(" %s %.0f ms wall / %.0f ms CPU;", v.name.c_str(), 1e3 * v.precompute_wall,
                1e3 * v.precompute_cpu);
  std::printf("\n\n");
  std::printf(
      "| backend | accepted | position error mean / max mm | heading error mean / max deg | "
      "wall ms median / mean / p95 / max | CPU ms median / mean / p95 / max | search ms "
      "(median) | ICP + refinement ms (median) | wall ms median, accepted only | median wall / 20 "
      "ms | median wall / ours | "
      "median CPU / ours |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Variant& v : variants) {
    int accepted = 0;
    double esum = 0.0, emax = 0.0, asum = 0.0, amax = 0.0;
    for (std::size_t i = 0; i < sensors; ++i) {
      if (!v.accepted[i]) continue;
      ++accepted;
      const double e = std::hypot(v.pose[i].x - fleet[i].truth.x, v.pose[i].y - fleet[i].truth.y);
      const double a =
          std::abs(geometry::wrap_angle(v.pose[i].theta - fleet[i].truth.theta)) / kDeg;
      esum += e, asum += a;
      emax = std::max(emax, e), amax = std::max(amax, a);
    }
    const std::vector<double> wall = per_sensor(v.wall), cpu = per_sensor(v.cpu);
    std::vector<double> wall_accepted;
    for (std::size_t i = 0; i < sensors; ++i)
      if (v.accepted[i]) wall_accepted.push_back(wall[i]);
    const double n = std::max(1, accepted);
    char icp[32] = "-";
    if (v.backend) std::snprintf(icp, sizeof icp, "%.1f", median(per_sensor(v.icp)));
    std::printf(
        "| %s | %d/%zu | %.1f / %.1f | %.2f / %.2f | %s | %s | %.1f | %s | %.1f | %.2fx | %.2fx | "
        "%.2fx |\n",
        v.name.c_str(), accepted, sensors, 1e3 * esum / n, 1e3 * emax, asum / n, amax,
        stats(wall).c_str(), stats(cpu).c_str(), median(per_sensor(v.search)), icp,
        median(wall_accepted), median(wall) / kTargetMs,
        ours_wall > 0 ? median(wall) / ours_wall : 0.0,
        ours_cpu > 0 ? median(cpu) / ours_cpu : 0.0);
  }
  std::printf("\n");
  for (const Variant& v : variants) {
    for (std::size_t i = 0; i < sensors; ++i)
      if (!v.accepted[i])
        std::printf("%s: sensor %zu rejected: %s\n", v.name.c_str(), i, v.detail[i].c_str());
    if (v.unstable)
      std::printf("%s: %d sensors' answers changed between rounds\n", v.name.c_str(), v.unstable);
  }

  // Diagnostic: how much of ours' "ICP + refinement" is the refinement. The two
  // refine_on_field() calls of register_impl (from ICP's pose and from the global match's)
  // re-run here on a field built like the Registrar's; their cost depends on the lattice,
  // not on the start, so the final and the search pose stand in for both.
  if (ours) {
    const LikelihoodField field(ours->registrar->robot_points(), defaults.field);
    std::vector<double> refine_ms;
    for (std::size_t i = 0; i < sensors; ++i) {
      const RegistrationResult res =
          ours->registrar->register_map_in(fleet[i].map, std::nullopt, &fleet[i].median);
      if (!res.accepted) continue;
      std::vector<double> rs;
      for (int r = 0; r < rounds; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const FieldRefinement a = refine_on_field(field, fleet[i].median, res.pose, defaults.field);
        const FieldRefinement b =
            refine_on_field(field, fleet[i].median, res.search_pose, defaults.field);
        rs.push_back(1e3 *
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        static_cast<void>(a), static_cast<void>(b);
      }
      refine_ms.push_back(median(rs));
    }
    std::printf(
        "ours, accepted sensors: the two field refinements alone take %.1f ms (median wall, "
        "re-run outside the registration); %zu median points per sensor (median)\n",
        median(refine_ms), [&] {
          std::vector<double> n;
          for (const Sensor& s : fleet) n.push_back(static_cast<double>(s.median.size()));
          return static_cast<std::size_t>(median(n));
        }());
  }
  return 0;
}

// sensornet-icp-bench: our 2D ICP against PCL's on the csm scan-matching protocol
// (tests/registration/support/csm_protocol.hpp): laserazosSM3's 778 scans, each matched
// against itself displaced by a random offset up to [0.2 m, 0.2 m, 45 deg], success
// within 1 mm and 0.001 rad. Every backend runs on the same trials (same generator and
// seed as tests/registration/icp_csm_protocol_test.cpp), interleaved trial by trial
// so that a load change on the machine hits them alike; one thread.
//
// Backends:
//   ours              icp_point_to_line with the rotation search, no trimming (the csm
//                     test's configuration)
//   pcl-icp           PCL IterativeClosestPoint, 2D solver (TransformationEstimation2D)
//   pcl-icp-plane     PCL IterativeClosestPointWithNormals, point-to-plane LM over x, y, yaw
//   pcl-gicp          PCL GeneralizedIterativeClosestPoint, plane-to-plane covariances
// (see common/registration/include/sensornet/registration/pcl_icp.hpp).
//
// Default: every scan x 10 trials (7,780 trials per backend; all four backends take
// about 50 ms per trial together, so the full protocol, --trials 100 = 77,800 trials, is
// about an hour for all and 6-7 minutes for ours alone: --trials 100 --backends ours).
// --stride/--scans for smaller subsets, e.g. --stride 10 (778 trials).
// Prints one row per backend: success, mean/median error, mean iterations, CPU and wall
// ms per registration and the ratios against ours (CPU time: backend / ours; success:
// backend / ours). CPU time is the figure on a loaded machine. Progress on stderr.

#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "sensornet/registration/icp.hpp"
#include "sensornet/registration/pcl_icp.hpp"
#include "sensornet/testing/csm_protocol.hpp"
#include "sensornet/version.hpp"

namespace {

using namespace sensornet;
using namespace sensornet::registration;

using Matcher = std::function<IcpResult(const std::vector<Point2D>&, const std::vector<Point2D>&)>;

struct Backend {
  std::string name;
  Matcher match;
  std::vector<double> translation_errors;  // m
  std::vector<double> rotation_errors;     // rad
  std::size_t successes = 0;
  std::size_t converged = 0;
  double iterations = 0.0;
  double seconds = 0.0;      // wall
  double cpu_seconds = 0.0;  // process CPU time (counts any helper thread, e.g. OpenMP's)
};

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"sensornet ICP benchmark: ours vs PCL ICP / GICP on the csm protocol"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  std::string data = SENSORNET_DATA_DIR;
  std::size_t stride = 1;
  int trials = 10;
  std::size_t max_scans = 0;
  std::string backends_arg = "ours,pcl-icp,pcl-icp-plane,pcl-gicp";
  // 5 m (PCL's GICP default): on every 10th scan x 3 trials, success rose from 0.5 to
  // 5 m for every PCL variant and stayed the same at 10 and 30 m (the 45-degree offsets
  // move far points by metres); 100 instead of 50 iterations changed nothing.
  double pcl_distance = 5.0;
  int pcl_iterations = PclIcpOptions{}.max_iterations;
  bool quick = false;
  cli.add_option("--data", data, "the data directory (holds icp/laserazosSM3.log.gz)");
  cli.add_option("--stride", stride, "every stride-th scan (1: all 778)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--trials", trials, "trials per scan (100: the full protocol)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--scans", max_scans, "only the first N scans of the log (0: all)");
  cli.add_option("--backends", backends_arg,
                 "comma-separated: ours, pcl-icp, pcl-icp-plane, pcl-gicp (ours first: the "
                 "ratios need it)");
  cli.add_option("--pcl-max-distance", pcl_distance, "PCL max correspondence distance, m");
  cli.add_option("--pcl-max-iterations", pcl_iterations, "PCL max iterations");
  cli.add_flag("--quick", quick, "every 50th scan x 2 trials: checks that the bench runs");
  CLI11_PARSE(cli, argc, argv);
  if (quick) {
    stride = 50;
    trials = 2;
  }

  IcpOptions ours;
  ours.rotation_search.enabled = true;
  ours.trim_fraction = 1.0;
  PclIcpOptions pcl;
  pcl.max_correspondence_distance = pcl_distance;
  pcl.max_iterations = pcl_iterations;

  std::vector<Backend> backends;
  std::stringstream list(backends_arg);
  for (std::string name; std::getline(list, name, ',');) {
    Backend b;
    b.name = name;
    if (name == "ours") {
      b.match = [ours](const auto& s, const auto& t) { return icp_point_to_line(s, t, {}, ours); };
    } else if (name == "pcl-icp" || name == "pcl-icp-plane" || name == "pcl-gicp") {
      PclIcpOptions o = pcl;
      o.variant = name == "pcl-icp"         ? PclVariant::kIcp
                  : name == "pcl-icp-plane" ? PclVariant::kIcpPointToPlane
                                            : PclVariant::kGicp;
      b.match = [o](const auto& s, const auto& t) { return icp_pcl(s, t, {}, o); };
    } else {
      std::fprintf(stderr, "unknown backend '%s'\n", name.c_str());
      return 2;
    }
    backends.push_back(std::move(b));
  }

  const auto log = testing::csm::log_path(data);
  if (!std::filesystem::exists(log)) {
    std::fprintf(stderr, "no %s\n", log.c_str());
    return 1;
  }
  const auto scans = testing::csm::read_scans(log);
  const std::size_t n_scans = max_scans > 0 ? std::min(max_scans, scans.size()) : scans.size();
  const auto plan = testing::csm::make_trials(n_scans, stride, trials);
  std::printf("csm protocol on %s: %zu scans, every %zu-th x %d trials = %zu trials per backend\n",
              log.filename().c_str(), n_scans, stride, trials, plan.size());
  std::fflush(stdout);

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_report = start;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const auto& trial = plan[i];
    const auto& target = scans[trial.scan];
    const auto source = testing::csm::displaced(target, trial.truth);
    for (auto& b : backends) {
      const double c0 = cpu_now();
      const auto t0 = Clock::now();
      const IcpResult r = b.match(source, target);
      b.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      b.cpu_seconds += cpu_now() - c0;
      const auto e = testing::csm::error(r.pose, trial.truth);
      b.translation_errors.push_back(e.translation);
      b.rotation_errors.push_back(e.rotation);
      if (e.success()) ++b.successes;
      if (r.converged) ++b.converged;
      b.iterations += r.iterations;
    }
    const auto now = Clock::now();
    if (now - last_report > std::chrono::seconds(10) || i + 1 == plan.size()) {
      last_report = now;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double done = static_cast<double>(i + 1);
      std::fprintf(stderr, "  %zu / %zu trials (scan %zu), %.0f s, ~%.0f s left;", i + 1,
                   plan.size(), trial.scan, elapsed,
                   elapsed / done * (static_cast<double>(plan.size()) - done));
      for (const auto& b : backends) {
        std::fprintf(stderr, " %s %.2f %%", b.name.c_str(),
                     100.0 * static_cast<double>(b.successes) / done);
      }
      std::fprintf(stderr, "\n");
    }
  }

  const double n = static_cast<double>(plan.size());
  const Backend* ref = backends.front().name == "ours" ? &backends.front() : nullptr;
  const double ref_ms = ref != nullptr ? 1e3 * ref->cpu_seconds / n : 0.0;
  const double ref_rate = ref != nullptr ? static_cast<double>(ref->successes) / n : 0.0;
  std::printf(
      "\n| backend | trials | success | converged | mean error (mm / deg) | median error (mm / "
      "deg) | mean iterations | CPU ms per registration | wall ms | CPU time vs ours | success "
      "vs ours |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& b : backends) {
    const double rate = static_cast<double>(b.successes) / n;
    const double ms = 1e3 * b.cpu_seconds / n;
    char time_ratio[32] = "-";
    char success_ratio[32] = "-";
    if (ref != nullptr) std::snprintf(time_ratio, sizeof time_ratio, "%.2fx", ms / ref_ms);
    if (ref != nullptr && ref_rate > 0.0) {
      std::snprintf(success_ratio, sizeof success_ratio, "%.4f", rate / ref_rate);
    }
    std::printf(
        "| %s | %zu | %.3f %% (%zu failed) | %.1f %% | %.1f / %.3f | %.4f / %.5f | %.2f | %.2f | "
        "%.2f | %s | %s |\n",
        b.name.c_str(), plan.size(), 100.0 * rate, plan.size() - b.successes,
        100.0 * static_cast<double>(b.converged) / n, 1e3 * mean(b.translation_errors),
        mean(b.rotation_errors) * 180.0 / M_PI, 1e3 * median(b.translation_errors),
        median(b.rotation_errors) * 180.0 / M_PI, b.iterations / n, ms, 1e3 * b.seconds / n,
        time_ratio, success_ratio);
  }
  std::printf(
      "\nsuccess: error < 1 mm and < 0.001 rad. Iterations: ours, of the winning ICP run of "
      "the rotation search (about 4 runs per registration); PCL, nr_iterations_. Time: process CPU "
      "time (and wall) of the whole call, one thread (ours includes the rotation search and "
      "the covariance; PCL's includes the inlier count). The ratios use CPU time.\n");
  return 0;
}

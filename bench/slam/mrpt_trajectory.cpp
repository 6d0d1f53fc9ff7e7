// sensornet-mrpt-trajectory: MRPT rbpf-slam's final most likely path as one pose per scan,
// in the `timestamp x y theta` format that sensornet-eval scores.
//
//   sensornet-mrpt-trajectory --rawlog R.rawlog --ini USED.ini --path OUT/most_likely_path.txt
//                             --odometry ODOM.txt [--ref REF.txt] --out EST.txt
//
// rbpf-slam writes most_likely_path.txt at the end: the path of the particle with the
// largest weight, one pose per particle-filter step. The filter does not run on every
// scan: CMetricMapBuilderRBPF accumulates the odometry of each action and runs a step
// only when the accumulated increment exceeds localizeLinDistance / localizeAngDistance
// (or a map insertion is due: insertionLinDistance / insertionAngDistance, or it is the
// first frame). This program replays that decision exactly (same options loaded from the
// same .ini with MRPT's own loader, same increments read back from the rawlog, same
// CPose3D arithmetic), so that path entry k is known to belong to scan s_k, and gives
// every scan j the pose that particle holds for it: path(s_k) + (odometry from s_k to j),
// with s_k the last filter step at or before j. The number of path entries must match
// the replay (one initial pose plus one per step, or one per step); otherwise it fails.
//
// MRPT starts at the origin; the result is moved into the odometry frame by composing the
// first scan's odometry pose (first line of --odometry, as written by
// sensornet-carmen2rawlog) on the left. Timestamps come from --ref by order (pair by
// order: Orebro's are all 0), or from --odometry without --ref: sensornet-carmen2rawlog
// writes there every scan's FLASER timestamp in file order, to the microsecond, which is
// what the benchmark's relations files refer to (data/benchmark: no reference trajectory;
// Intel's timestamps are not sorted, the order of the file is kept).

#include <mrpt/config/CConfigFile.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/slam/CMetricMapBuilderRBPF.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct Options {
  std::filesystem::path rawlog;
  std::filesystem::path ini;
  std::filesystem::path path;
  std::filesystem::path odometry;
  std::filesystem::path ref;
  std::filesystem::path out;
  std::string section = "MappingApplication";
};

struct Stamped {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

// `timestamp x y theta` lines ('#' comments and blank lines skipped).
std::vector<Stamped> read_trajectory(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<Stamped> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Stamped s;
    if (!(ss >> s.t >> s.x >> s.y >> s.theta))
      throw std::runtime_error(file.string() + ": bad line: " + line);
    out.push_back(s);
  }
  return out;
}

// rbpf-slam's most_likely_path.txt: `x y yaw` per line.
std::vector<mrpt::poses::CPose3D> read_path(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<mrpt::poses::CPose3D> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '%' || line[0] == '#') continue;
    std::istringstream ss(line);
    double x = 0.0;
    double y = 0.0;
    double yaw = 0.0;
    if (!(ss >> x >> y >> yaw)) throw std::runtime_error(file.string() + ": bad line: " + line);
    out.emplace_back(x, y, 0.0, yaw, 0.0, 0.0);
  }
  return out;
}

int run(const Options& opt) {
  mrpt::config::CConfigFile ini(opt.ini.string());
  mrpt::slam::CMetricMapBuilderRBPF::TConstructionOptions rbpf;
  rbpf.loadFromConfigFile(ini, opt.section);

  // Replay: increments and filter steps.
  mrpt::io::CFileGZInputStream raw_file;
  if (!raw_file.open(opt.rawlog.string()))
    throw std::runtime_error("cannot read " + opt.rawlog.string());
  auto archive = mrpt::serialization::archiveFrom(raw_file);
  std::vector<mrpt::poses::CPose3D> increments;
  std::vector<bool> is_step;
  mrpt::poses::CPose3D since_localization;
  mrpt::poses::CPose3D since_map_update;
  bool first = true;
  for (;;) {
    mrpt::obs::CActionCollection::Ptr actions;
    mrpt::obs::CSensoryFrame::Ptr frame;
    std::size_t entry = 0;
    if (!mrpt::obs::CRawlog::readActionObservationPair(archive, actions, frame, entry)) break;
    const auto move = actions->getActionByClass<mrpt::obs::CActionRobotMovement2D>();
    if (!move) throw std::runtime_error("rawlog action without CActionRobotMovement2D");
    const mrpt::poses::CPose3D inc(move->poseChange->getMeanVal());
    increments.push_back(inc);
    since_localization += inc;
    since_map_update += inc;
    const bool map_update =
        first || since_map_update.norm() > static_cast<double>(rbpf.insertionLinDistance) ||
        std::abs(since_map_update.yaw()) > static_cast<double>(rbpf.insertionAngDistance);
    const bool localization =
        map_update || since_localization.norm() > static_cast<double>(rbpf.localizeLinDistance) ||
        std::abs(since_localization.yaw()) > static_cast<double>(rbpf.localizeAngDistance);
    if (localization) since_localization = mrpt::poses::CPose3D();
    if (map_update) since_map_update = mrpt::poses::CPose3D();
    is_step.push_back(localization);
    first = false;
  }
  const std::size_t scans = increments.size();
  std::size_t steps = 0;
  for (bool s : is_step) steps += s ? 1 : 0;

  const auto path = read_path(opt.path);
  std::size_t offset = 0;  // path entries before the first filter step
  if (path.size() == steps + 1) {
    offset = 1;
  } else if (path.size() != steps) {
    std::cerr << "sensornet-mrpt-trajectory: " << opt.path.string() << " has " << path.size()
              << " poses, the replay of " << scans << " scans with localize/insert thresholds "
              << rbpf.localizeLinDistance << " m/" << mrpt::RAD2DEG(rbpf.localizeAngDistance)
              << " deg, " << rbpf.insertionLinDistance << " m/"
              << mrpt::RAD2DEG(rbpf.insertionAngDistance) << " deg gives " << steps
              << " filter steps\n";
    return 1;
  }

  const auto odometry = read_trajectory(opt.odometry);
  if (odometry.size() != scans)
    throw std::runtime_error(opt.odometry.string() + " has " + std::to_string(odometry.size()) +
                             " poses, the rawlog " + std::to_string(scans) + " scans");
  std::vector<Stamped> stamps_from = odometry;
  if (!opt.ref.empty()) {
    stamps_from = read_trajectory(opt.ref);
    if (stamps_from.size() != scans)
      throw std::runtime_error(opt.ref.string() + " has " + std::to_string(stamps_from.size()) +
                               " poses, the rawlog " + std::to_string(scans) + " scans");
  }
  const mrpt::poses::CPose3D origin(odometry.front().x, odometry.front().y, 0.0,
                                    odometry.front().theta, 0.0, 0.0);

  std::ofstream out(opt.out);
  if (!out) throw std::runtime_error("cannot write " + opt.out.string());
  out << "# timestamp x y theta (MRPT rbpf-slam most likely path, one pose per scan; " << steps
      << " filter steps over " << scans << " scans)\n";
  std::size_t k = offset;  // path index of the current step
  mrpt::poses::CPose3D step_pose;
  mrpt::poses::CPose3D since_step;
  bool seen_step = false;
  for (std::size_t j = 0; j < scans; ++j) {
    if (is_step[j]) {
      if (seen_step) ++k;
      seen_step = true;
      step_pose = path[k];
      since_step = mrpt::poses::CPose3D();
    } else {
      since_step += increments[j];
    }
    const mrpt::poses::CPose3D pose = origin + (step_pose + since_step);
    char line[160];
    std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f\n", stamps_from[j].t, pose.x(), pose.y(),
                  pose.yaw());
    out << line;
  }
  std::cout << "sensornet-mrpt-trajectory: " << scans << " poses (" << steps << " filter steps, "
            << path.size() << " path entries) -> " << opt.out.string() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"MRPT rbpf-slam most likely path to one `timestamp x y theta` pose per scan"};
  app.add_option("--rawlog", opt.rawlog, "the rawlog rbpf-slam ran on")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--ini", opt.ini, "the .ini rbpf-slam ran with")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--path", opt.path, "rbpf-slam's most_likely_path.txt")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--odometry", opt.odometry,
                 "raw odometry per scan (sensornet-carmen2rawlog --odometry)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--ref", opt.ref, "reference trajectory: its timestamps are used, by order")
      ->check(CLI::ExistingFile);
  app.add_option("--out", opt.out, "output trajectory")->required();
  app.add_option("--section", opt.section, "the .ini section of the RBPF options");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::cerr << "sensornet-mrpt-trajectory: " << e.what() << "\n";
    return 1;
  }
}

// sensornet-carmen2rawlog: a CARMEN log (FLASER scans, plain or gzip) to an MRPT rawlog
// in the "actions-observations" format that MRPT's rbpf-slam reads, written with MRPT's
// own serialization (gzip-compressed, as MRPT reads it transparently).
//
//   sensornet-carmen2rawlog --carmen LOG --out OUT.rawlog [--odometry ODOM.txt]
//                           [--max-range M] [--motion-model gaussian|thrun]
//                           [--laser-pose auto|X,Y,THETA]
//
// Per scan, in file order: one CActionCollection holding a CActionRobotMovement2D (the
// odometry increment from the previous scan's FLASER odometry pose to this one's; zero
// for the first scan, whose pose is MRPT's origin), then one CSensoryFrame holding a
// CObservation2DRangeScan. Unlike MRPT 2.5.8's own carmen2rawlog, every record keeps the
// log's real timestamp (Orebro's are all 0: that is the data), and the scan geometry
// follows the beam count as sensornet's CARMEN reader does (angle_min = -90 deg; 180 or
// 181 beams: 1 deg apart, 360 or 361: 0.5 deg; otherwise n beams spread over 180 deg),
// never an assumed 90 deg aperture. rbpf-slam is given no observation-only records.
//
// Geometry in MRPT terms: ray i of a right-to-left scan points at -aperture/2 +
// i * aperture/(n-1), so aperture = (n-1) * increment (179 deg for 180 beams) and the
// sensor pose carries a yaw of angle_min + aperture/2 (-0.5 deg for 180 beams, 0 for 181)
// so that ray i points where CARMEN's does, composed after the laser's mounting on the
// robot. The odometry increments are those of the FLASER odometry fields (the robot's
// pose; ODOM lines are not used), so MRPT's robot frame is the CARMEN robot frame.
//
// Mounting (--laser-pose, default auto), in this order: the given X,Y,THETA (m, m, rad);
// PARAM robot_frontlaser_offset / _side_offset / _angular_offset (the last setting wins:
// FR079's -0.04 m); the FLASER laser pose in the frame of its odometry pose, if it is the
// same in every scan (within 1 mm / 1 mrad) and under 1 m; otherwise none. The same rules
// as robot_node's CARMEN input. In the noisy logs and in Intel both FLASER poses are the
// same (no offset); in the corrected logs they differ by far more than 1 m (none).
//
// No return: sensornet's reader decides the log's no-return threshold (SICK error codes:
// >= 81.83 m, or Orebro's 32.759..32.767 m; --max-range M forces "readings >= M"). Such
// readings are marked invalid and maxRange is set just below the threshold.
//
// --odometry writes the raw odometry trajectory (the FLASER odometry fields) as
// `timestamp x y theta` per scan: the baseline row of the SLAM comparison.
//
// The motion model (stored in each action, and used by rbpf-slam for the accumulated
// increments) is MRPT's default Gaussian model unless --motion-model thrun.

#include <mrpt/core/Clock.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CArchive.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "sensornet/logs/carmen_reader.hpp"

namespace {

struct Options {
  std::filesystem::path carmen;
  std::filesystem::path out;
  std::filesystem::path odometry;
  float max_range = 0.0F;
  std::string motion_model = "gaussian";
  std::string laser_pose = "auto";
};

mrpt::poses::CPose2D to_mrpt(const sensornet::Pose2D& p) {
  return mrpt::poses::CPose2D(p.x, p.y, p.theta);
}

constexpr double kSameOffset = 1e-3;     // m (FLASER poses are printed to 1e-6)
constexpr double kSameAngle = 1e-3;      // rad
constexpr double kMaxMountOffset = 1.0;  // m: a laser sits on the robot

std::optional<double> param_number(const sensornet::logs::ScanLog& log, const std::string& name) {
  std::optional<double> value;
  for (const auto& p : log.params) {
    if (p.name != name) continue;
    char* end = nullptr;
    const double v = std::strtod(p.value.c_str(), &end);
    if (end != p.value.c_str() && *end == '\0' && std::isfinite(v)) value = v;
  }
  return value;  // the last setting wins, as in CARMEN's param server
}

// The laser's pose on the robot and where it came from (see the header comment).
std::pair<mrpt::poses::CPose2D, std::string> mounting(const sensornet::logs::ScanLog& log,
                                                      const std::string& given) {
  if (given != "auto") {
    double x = 0.0;
    double y = 0.0;
    double theta = 0.0;
    char tail = 0;
    if (std::sscanf(given.c_str(), "%lf,%lf,%lf%c", &x, &y, &theta, &tail) != 3)
      throw std::runtime_error("--laser-pose wants auto or X,Y,THETA, not '" + given + "'");
    return {mrpt::poses::CPose2D(x, y, theta), "--laser-pose"};
  }
  if (const auto forward = param_number(log, "robot_frontlaser_offset")) {
    return {mrpt::poses::CPose2D(
                *forward, param_number(log, "robot_frontlaser_side_offset").value_or(0.0),
                param_number(log, "robot_frontlaser_angular_offset").value_or(0.0)),
            "PARAM robot_frontlaser_*"};
  }
  if (log.scans.empty()) return {mrpt::poses::CPose2D(), "none"};
  const auto between = [](const sensornet::logs::ScanRecord& s) {
    return to_mrpt(s.pose) - to_mrpt(s.odom_pose);  // laser pose in the odometry pose's frame
  };
  const mrpt::poses::CPose2D first = between(log.scans.front());
  if (std::hypot(first.x(), first.y()) > kMaxMountOffset) return {mrpt::poses::CPose2D(), "none"};
  for (const auto& s : log.scans) {
    const mrpt::poses::CPose2D m = between(s);
    if (std::hypot(m.x() - first.x(), m.y() - first.y()) > kSameOffset ||
        std::abs(mrpt::math::wrapToPi(m.phi() - first.phi())) > kSameAngle)
      return {mrpt::poses::CPose2D(), "none"};
  }
  return {first, "FLASER laser vs odometry poses"};
}

mrpt::obs::CObservation2DRangeScan::Ptr make_scan(const sensornet::logs::ScanRecord& rec,
                                                  const mrpt::poses::CPose2D& mount) {
  const auto& scan = rec.scan;
  const std::size_t n = scan.ranges.size();
  auto obs = mrpt::obs::CObservation2DRangeScan::Create();
  obs->sensorLabel = "FLASER";
  obs->timestamp = mrpt::Clock::fromDouble(rec.timestamp);
  obs->rightToLeft = true;  // CARMEN: first reading on the right
  const double increment = static_cast<double>(scan.angle_increment);
  const double aperture = static_cast<double>(n - 1) * increment;
  obs->aperture = static_cast<float>(aperture);
  const double yaw = static_cast<double>(scan.angle_min) + aperture / 2.0;
  obs->sensorPose = mrpt::poses::CPose3D(mount.x(), mount.y(), 0.0, mount.phi() + yaw, 0.0, 0.0);
  obs->maxRange = scan.range_max;  // just below the no-return threshold
  obs->resizeScan(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float r = scan.ranges[i];
    const bool valid = std::isfinite(r) && r > scan.range_min && r <= scan.range_max;
    obs->setScanRange(i, valid ? r : scan.range_max);
    obs->setScanRangeValidity(i, valid);
  }
  return obs;
}

int run(const Options& opt) {
  sensornet::logs::ReaderOptions ro;
  ro.max_range = opt.max_range;
  ro.read_odometry = false;  // the FLASER odometry fields are used, not ODOM lines
  ro.read_params = true;     // the laser mounting (PARAM robot_frontlaser_*)
  // The whole log in memory (a few MB of text; PARAM lines may follow the first scans).
  const sensornet::logs::ScanLog log = sensornet::logs::read_log(opt.carmen, ro);
  const auto [mount, mount_source] = mounting(log, opt.laser_pose);

  mrpt::io::CFileGZOutputStream out_file;
  if (!out_file.open(opt.out.string(), 1)) {
    std::cerr << "sensornet-carmen2rawlog: cannot write " << opt.out << "\n";
    return 1;
  }
  auto archive = mrpt::serialization::archiveFrom(out_file);

  std::ofstream odom_out;
  if (!opt.odometry.empty()) {
    odom_out.open(opt.odometry);
    if (!odom_out) {
      std::cerr << "sensornet-carmen2rawlog: cannot write " << opt.odometry << "\n";
      return 1;
    }
    odom_out << "# timestamp x y theta (raw odometry: FLASER odom fields of "
             << opt.carmen.filename().string() << ")\n";
  }

  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion;
  motion.modelSelection = opt.motion_model == "thrun"
                              ? mrpt::obs::CActionRobotMovement2D::mmThrun
                              : mrpt::obs::CActionRobotMovement2D::mmGaussian;

  std::optional<mrpt::poses::CPose2D> previous;
  std::size_t scans = 0;
  std::size_t invalid = 0;
  std::size_t beams_total = 0;
  float min_threshold = 0.0F;
  std::size_t first_beams = 0;
  for (const auto& scan_record : log.scans) {
    const auto* rec = &scan_record;
    const mrpt::poses::CPose2D odom = to_mrpt(rec->odom_pose);
    const mrpt::poses::CPose2D increment = previous ? odom - *previous : mrpt::poses::CPose2D();
    previous = odom;

    mrpt::obs::CActionRobotMovement2D move;
    move.timestamp = mrpt::Clock::fromDouble(rec->timestamp);
    move.estimationMethod = mrpt::obs::CActionRobotMovement2D::emOdometry;
    move.rawOdometryIncrementReading = increment;
    move.computeFromOdometry(increment, motion);
    mrpt::obs::CActionCollection actions;
    actions.insert(move);

    auto obs = make_scan(*rec, mount);
    for (std::size_t i = 0; i < obs->getScanSize(); ++i)
      if (!obs->getScanRangeValidity(i)) ++invalid;
    beams_total += obs->getScanSize();
    if (scans == 0) first_beams = obs->getScanSize();
    if (scans == 0 || rec->scan.range_max < min_threshold) min_threshold = rec->scan.range_max;
    mrpt::obs::CSensoryFrame frame;
    frame.insert(obs);

    archive << actions << frame;

    if (odom_out.is_open()) {
      char line[160];
      std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f\n", rec->timestamp, rec->odom_pose.x,
                    rec->odom_pose.y, rec->odom_pose.theta);
      odom_out << line;
    }
    ++scans;
  }

  const auto& stats = log.stats;
  if (!stats.stream_error.empty()) {
    std::cerr << "sensornet-carmen2rawlog: " << stats.stream_error << "\n";
    return 1;
  }
  if (scans == 0) {
    std::cerr << "sensornet-carmen2rawlog: no FLASER scan in " << opt.carmen << "\n";
    return 1;
  }
  std::cout << "sensornet-carmen2rawlog: " << scans << " scans (" << first_beams
            << " beams in the first), " << invalid << " of " << beams_total
            << " readings no return (maxRange down to " << min_threshold << " m), "
            << stats.malformed << " malformed lines skipped"
            << (log.timestamps_increasing
                    ? ""
                    : "; timestamps not increasing (" + std::to_string(stats.stamp_anomalies) +
                          " scans; kept in file order)")
            << "; laser mounting x=" << mount.x() << " y=" << mount.y() << " theta=" << mount.phi()
            << " (" << mount_source << ") -> " << opt.out.string() << "\n";
  if (!stats.first_error.empty())
    std::cout << "  first malformed line: " << stats.first_error << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"CARMEN log to MRPT rawlog (actions-observations) for rbpf-slam"};
  app.add_option("--carmen", opt.carmen, "CARMEN log (plain or .gz)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", opt.out, "output rawlog (gzip-compressed)")->required();
  app.add_option("--odometry", opt.odometry,
                 "also write the raw odometry as `timestamp x y theta` per scan");
  app.add_option("--max-range", opt.max_range,
                 "readings >= this mean no return (default: automatic, SICK codes)");
  app.add_option("--motion-model", opt.motion_model, "odometry motion model stored in the actions")
      ->check(CLI::IsMember({"gaussian", "thrun"}));
  app.add_option("--laser-pose", opt.laser_pose,
                 "laser mounting on the robot: auto (PARAM, else FLASER poses) or X,Y,THETA")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::cerr << "sensornet-carmen2rawlog: " << e.what() << "\n";
    return 1;
  }
}

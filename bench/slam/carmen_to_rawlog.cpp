// sensornet-carmen2rawlog: a CARMEN log (FLASER scans, plain or gzip) to an MRPT rawlog
// in the "actions-observations" format that MRPT's rbpf-slam reads, written with MRPT's
// own serialization (gzip-compressed, as MRPT reads it transparently).
//
//   sensornet-carmen2rawlog --carmen LOG --out OUT.rawlog [--odometry ODOM.txt]
//                           [--max-range M] [--motion-model gaussian|thrun]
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
// sensor pose (x = y = z = 0: all poses in these logs are laser poses) carries a yaw of
// angle_min + aperture/2 (-0.5 deg for 180 beams, 0 for 181) so that ray i points where
// CARMEN's does. MRPT's robot frame is thereby the CARMEN laser frame, and its poses are
// directly comparable with the log's reference poses.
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
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "sensornet/logs/carmen_reader.hpp"

namespace {

struct Options {
  std::filesystem::path carmen;
  std::filesystem::path out;
  std::filesystem::path odometry;
  float max_range = 0.0F;
  std::string motion_model = "gaussian";
};

mrpt::poses::CPose2D to_mrpt(const sensornet::Pose2D& p) {
  return mrpt::poses::CPose2D(p.x, p.y, p.theta);
}

mrpt::obs::CObservation2DRangeScan::Ptr make_scan(const sensornet::logs::ScanRecord& rec) {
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
  obs->sensorPose = mrpt::poses::CPose3D(0.0, 0.0, 0.0, yaw, 0.0, 0.0);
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
  sensornet::logs::CarmenReader reader(opt.carmen, ro);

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
  while (auto rec = reader.next_scan()) {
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

    auto obs = make_scan(*rec);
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

  const auto& stats = reader.stats();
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
            << (reader.timestamps_increasing() ? ""
                                               : "; timestamps not increasing (kept as in the log)")
            << " -> " << opt.out.string() << "\n";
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
  CLI11_PARSE(app, argc, argv);
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::cerr << "sensornet-carmen2rawlog: " << e.what() << "\n";
    return 1;
  }
}

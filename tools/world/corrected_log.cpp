#include "corrected_log.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/io/atomic_file.hpp"

namespace sensornet::worlds {
namespace {

// Writes plain or gzip text into `file` (a temporary), for `target`; every failure (open,
// write, close: a full disk shows at close) is an error naming the target.
class TextOut {
 public:
  TextOut(const std::filesystem::path& file, const std::filesystem::path& target)
      : path_(target.string()) {
    file_ = gzopen(file.c_str(), path_.ends_with(".gz") ? "wb9" : "wbT");
    if (file_ == nullptr) throw std::runtime_error(path_ + ": cannot open for writing");
  }
  TextOut(const TextOut&) = delete;
  TextOut& operator=(const TextOut&) = delete;
  ~TextOut() {
    if (file_ != nullptr) gzclose(file_);
  }
  void write(const std::string& text) {
    if (gzwrite(file_, text.data(), static_cast<unsigned>(text.size())) !=
        static_cast<int>(text.size()))
      throw std::runtime_error(path_ + ": write failed");
  }
  void close() {
    const int rc = gzclose(file_);
    file_ = nullptr;
    if (rc != Z_OK) throw std::runtime_error(path_ + ": write failed on close");
  }

 private:
  std::string path_;
  gzFile file_ = nullptr;
};

}  // namespace

CorrectedLogStats write_corrected_log(const logs::ScanLog& log, const eval::Trajectory& trajectory,
                                      const Pose2D& mounting, const std::filesystem::path& out,
                                      double stamp_tolerance) {
  std::vector<eval::StampedPose> poses = trajectory.poses;
  std::sort(poses.begin(), poses.end(),
            [](const eval::StampedPose& a, const eval::StampedPose& b) { return a.t < b.t; });
  const auto pose_at = [&](double t) -> const eval::StampedPose* {
    const auto it = std::lower_bound(poses.begin(), poses.end(), t,
                                     [](const eval::StampedPose& p, double v) { return p.t < v; });
    const eval::StampedPose* best = nullptr;
    for (auto c = it == poses.begin() ? it : it - 1; c != poses.end() && c <= it; ++c) {
      if (std::abs(c->t - t) <= stamp_tolerance &&
          (best == nullptr || std::abs(c->t - t) < std::abs(best->t - t)))
        best = &*c;
    }
    return best;
  };
  CorrectedLogStats stats;
  // Whole or not at all: under a temporary name until complete (sensornet/io/atomic_file.hpp).
  io::TemporaryPath file(out);
  TextOut text(file.path(), out);
  text.write(fmt::format(
      "# The scans of a raw CARMEN log at a trajectory's poses (sensornet-world "
      "--trajectory):\n# FLASER n ranges... laser_x laser_y laser_theta robot_x robot_y "
      "robot_theta timestamp host logger_timestamp\n# laser = robot x mounting ({:.4f}, "
      "{:.4f}, {:.6f})\n",
      mounting.x, mounting.y, mounting.theta));
  for (const logs::ScanRecord& s : log.scans) {
    const eval::StampedPose* p = pose_at(s.timestamp);
    if (p == nullptr) {
      ++stats.without_pose;
      continue;
    }
    const Pose2D robot{p->x, p->y, geometry::wrap_angle(p->theta)};
    const Pose2D laser = geometry::compose(robot, mounting);
    std::string line = fmt::format("FLASER {}", s.scan.ranges.size());
    for (const float r : s.scan.ranges) line += fmt::format(" {:.3f}", r);
    line += fmt::format(" {:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {} {:.6f}\n", laser.x,
                        laser.y, laser.theta, robot.x, robot.y, robot.theta, s.timestamp,
                        s.host.empty() ? std::string("sensornet") : s.host, s.logger_timestamp);
    text.write(line);
    ++stats.scans;
  }
  text.close();
  if (stats.scans == 0)
    throw std::runtime_error(out.string() + ": no scan of the log has a pose in " +
                             trajectory.name);
  file.commit();
  return stats;
}

}  // namespace sensornet::worlds

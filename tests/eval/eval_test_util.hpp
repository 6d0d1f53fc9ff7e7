#pragma once
// Helpers for the eval tests: building trajectories by hand, temporary files.

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensornet/eval/trajectory.hpp"

namespace sensornet::eval::testing {

constexpr double kPi = std::numbers::pi;
inline double deg(double d) { return d * kPi / 180.0; }

inline Trajectory make_trajectory(std::string name, std::vector<StampedPose> poses) {
  Trajectory t;
  t.name = std::move(name);
  t.poses = std::move(poses);
  for (std::size_t i = 0; i < t.poses.size(); ++i) t.lines.push_back(i + 1);
  return t;
}

// Poses obtained by composing relative motions (dx, dy, dtheta in the moving frame).
struct Step {
  double dx, dy, dtheta;
};
inline std::vector<StampedPose> integrate(const std::vector<Step>& steps, double dt = 0.1) {
  std::vector<StampedPose> poses{{0.0, 0.0, 0.0, 0.0}};
  for (const Step& s : steps) {
    const StampedPose& p = poses.back();
    const double c = std::cos(p.theta);
    const double sn = std::sin(p.theta);
    poses.push_back(
        {p.t + dt, p.x + c * s.dx - sn * s.dy, p.y + sn * s.dx + c * s.dy, p.theta + s.dtheta});
  }
  return poses;
}

// A temporary directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "sensornet-eval-XXXXXX");
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = path_ / name;
    std::ofstream(file) << text;
    return file;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace sensornet::eval::testing

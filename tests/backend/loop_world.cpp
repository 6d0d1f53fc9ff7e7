#include "loop_world.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/sim/world.hpp"
#include "sensornet/worlds/rooms_loop_world.hpp"

namespace sensornet::backend::testing {
namespace {

// The lanes of rooms_loop_world.hpp: north y = -0.4, east x = 7.3, south y = -5.6,
// west x = 0.8, driven clockwise.
std::vector<Pose2D> loop_path(double turn_step) {
  const Point2D corners[] = {{0.8, -0.4}, {7.3, -0.4}, {7.3, -5.6},
                             {0.8, -5.6}, {0.8, -0.4}, {4.8, -0.4}};
  std::vector<Pose2D> path;
  Pose2D p{corners[0].x, corners[0].y, 0.0};
  path.push_back(p);
  for (std::size_t k = 1; k < std::size(corners); ++k) {
    const double heading = std::atan2(corners[k].y - p.y, corners[k].x - p.x);
    // Turn on the spot in turn_step steps, then drive in 0.1 m steps.
    while (std::abs(geometry::wrap_angle(heading - p.theta)) > 1e-9) {
      const double d = geometry::wrap_angle(heading - p.theta);
      p.theta = geometry::wrap_angle(p.theta + std::clamp(d, -turn_step, turn_step));
      path.push_back(p);
    }
    const double length = std::hypot(corners[k].x - p.x, corners[k].y - p.y);
    const int steps = static_cast<int>(std::lround(length / 0.1));
    const Point2D from{p.x, p.y};
    for (int i = 1; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      p.x = from.x + t * (corners[k].x - from.x);
      p.y = from.y + t * (corners[k].y - from.y);
      path.push_back(p);
    }
  }
  return path;
}

// 360 beams over 270 degrees, 8 m: exact distances to the walls.
FrontEndScan scan_at(const sim::World& world, const Pose2D& pose) {
  constexpr int kBeams = 360;
  constexpr double kRange = 8.0;
  FrontEndScan scan;
  for (int i = 0; i < kBeams; ++i) {
    const double a = -0.75 * M_PI + 1.5 * M_PI * i / (kBeams - 1);
    const double r = world.cast(pose.x, pose.y, pose.theta + a, kRange);
    const bool hit = std::isfinite(r);
    const double d = hit ? r : kRange;
    scan.ray_ends.push_back({d * std::cos(a), d * std::sin(a)});
    scan.hit.push_back(hit ? 1 : 0);
  }
  return scan;
}

}  // namespace

LoopDrive drive_loop(double bias_per_metre, double turn_scale_error, double turn_step) {
  const sim::World world(worlds::rooms_loop_grid());
  LoopDrive drive;
  drive.truth = loop_path(turn_step);
  for (std::size_t k = 0; k < drive.truth.size(); ++k) {
    FrontEndScan scan = scan_at(world, drive.truth[k]);
    scan.stamp = Time::from_nanoseconds(static_cast<int64_t>(k) * 100'000'000);
    if (k == 0) {
      drive.dead_reckoning.push_back(drive.truth[0]);
    } else {
      Pose2D m = geometry::between(drive.truth[k - 1], drive.truth[k]);
      m.theta += bias_per_metre * std::hypot(m.x, m.y) + turn_scale_error * m.theta;
      scan.motion = m;
      drive.dead_reckoning.push_back(geometry::compose(drive.dead_reckoning.back(), m));
    }
    drive.scans.push_back(std::move(scan));
  }
  return drive;
}

}  // namespace sensornet::backend::testing

#include "sensornet/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::eval {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

void check_sizes(std::span<const StampedPose> est, std::span<const StampedPose> ref) {
  if (est.size() != ref.size()) {
    throw std::invalid_argument("paired trajectories differ in size: " +
                                std::to_string(est.size()) + " vs " + std::to_string(ref.size()));
  }
}

struct Stats {
  double mean = 0.0;
  double rmse = 0.0;
  double max = 0.0;
};

Stats stats_of(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (const double e : v) {
    sum += e;
    sum_sq += e * e;
    s.max = std::max(s.max, e);
  }
  const auto n = static_cast<double>(v.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  return s;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

Pose2D pose_of(const StampedPose& p) { return {p.x, p.y, p.theta}; }

}  // namespace

double wrap_angle(double radians) noexcept { return geometry::wrap_angle(radians); }

StampedPose Rigid2::apply(const StampedPose& p) const noexcept {
  const Point2D q = geometry::rotate(theta, {p.x, p.y});
  return {p.t, q.x + tx, q.y + ty, p.theta + theta};
}

Rigid2 align_rigid_2d(std::span<const StampedPose> est, std::span<const StampedPose> ref) {
  check_sizes(est, ref);
  if (est.empty()) throw std::invalid_argument("cannot align empty trajectories");
  const auto n = static_cast<double>(est.size());
  double ex = 0.0, ey = 0.0, rx = 0.0, ry = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    ex += est[i].x;
    ey += est[i].y;
    rx += ref[i].x;
    ry += ref[i].y;
  }
  ex /= n;
  ey /= n;
  rx /= n;
  ry /= n;
  // Minimising sum |R e_i + t - r_i|^2 over R in SO(2): with centred points, R(theta)
  // maximises sum r_i . R e_i = cos(theta) * dot + sin(theta) * cross.
  double dot = 0.0;
  double cross = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double ax = est[i].x - ex;
    const double ay = est[i].y - ey;
    const double bx = ref[i].x - rx;
    const double by = ref[i].y - ry;
    dot += ax * bx + ay * by;
    cross += ax * by - ay * bx;
  }
  Rigid2 t;
  t.theta = (dot == 0.0 && cross == 0.0) ? 0.0 : std::atan2(cross, dot);
  const Point2D e = geometry::rotate(t.theta, {ex, ey});
  t.tx = rx - e.x;
  t.ty = ry - e.y;
  return t;
}

AteResult compute_ate(std::span<const StampedPose> est, std::span<const StampedPose> ref) {
  check_sizes(est, ref);
  if (est.empty()) throw std::invalid_argument("ATE needs at least one pose pair");
  AteResult r;
  r.pairs = est.size();
  r.alignment = align_rigid_2d(est, ref);
  std::vector<double> errors;
  std::vector<double> heading;
  double unaligned_sq = 0.0;
  errors.reserve(est.size());
  heading.reserve(est.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    const StampedPose p = r.alignment.apply(est[i]);
    errors.push_back(std::hypot(p.x - ref[i].x, p.y - ref[i].y));
    heading.push_back(std::abs(wrap_angle(p.theta - ref[i].theta)) * kDeg);
    const double ux = est[i].x - ref[i].x;
    const double uy = est[i].y - ref[i].y;
    unaligned_sq += ux * ux + uy * uy;
  }
  const Stats s = stats_of(errors);
  r.rmse = s.rmse;
  r.mean = s.mean;
  r.max = s.max;
  r.median = median_of(errors);
  const Stats h = stats_of(heading);
  r.heading_rmse_deg = h.rmse;
  r.heading_max_deg = h.max;
  r.unaligned_rmse = std::sqrt(unaligned_sq / static_cast<double>(est.size()));
  return r;
}

RpeResult compute_rpe(std::span<const StampedPose> est, std::span<const StampedPose> ref,
                      std::size_t k) {
  check_sizes(est, ref);
  if (k == 0) throw std::invalid_argument("RPE step k must be at least 1");
  RpeResult r;
  r.k = k;
  if (k >= est.size()) return r;
  std::vector<double> trans;
  std::vector<double> rot;
  trans.reserve(est.size() - k);
  rot.reserve(est.size() - k);
  for (std::size_t i = 0; i + k < est.size(); ++i) {
    const Pose2D de = geometry::between(pose_of(est[i]), pose_of(est[i + k]));
    const Pose2D dr = geometry::between(pose_of(ref[i]), pose_of(ref[i + k]));
    // e = dr^-1 * de: its translation is R(-dr.theta) (de.t - dr.t), whose norm is |de.t - dr.t|.
    trans.push_back(std::hypot(de.x - dr.x, de.y - dr.y));
    // Its rotation from the unwrapped heading changes, wrapped once.
    const double turn_est = est[i + k].theta - est[i].theta;
    const double turn_ref = ref[i + k].theta - ref[i].theta;
    rot.push_back(std::abs(wrap_angle(turn_est - turn_ref)) * kDeg);
  }
  r.pairs = trans.size();
  const Stats t = stats_of(trans);
  const Stats a = stats_of(rot);
  r.trans_mean = t.mean;
  r.trans_rmse = t.rmse;
  r.trans_max = t.max;
  r.rot_mean_deg = a.mean;
  r.rot_rmse_deg = a.rmse;
  r.rot_max_deg = a.max;
  return r;
}

}  // namespace sensornet::eval

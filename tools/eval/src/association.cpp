#include "sensornet/eval/association.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace sensornet::eval {

const char* to_string(AssociationMethod method) noexcept {
  return method == AssociationMethod::kTimestamp ? "timestamp" : "order";
}

std::optional<std::string> timestamp_problem(const Trajectory& trajectory) {
  const auto& poses = trajectory.poses;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    if (poses[i].t > poses[i - 1].t) continue;
    const std::size_t line = i < trajectory.lines.size() ? trajectory.lines[i] : i + 1;
    return fmt::format("{}:{}: timestamp {} {} the previous one ({})", trajectory.name, line,
                       poses[i].t, poses[i].t == poses[i - 1].t ? "repeats" : "is before",
                       poses[i - 1].t);
  }
  return std::nullopt;
}

namespace {

Association by_order(const Trajectory& est, const Trajectory& ref) {
  Association a;
  a.method = AssociationMethod::kOrder;
  const std::size_t n = std::min(est.poses.size(), ref.poses.size());
  a.pairs.reserve(n);
  for (std::size_t i = 0; i < n; ++i) a.pairs.push_back({i, i});
  a.same_count = est.poses.size() == ref.poses.size();
  a.unmatched_est = est.poses.size() - n;
  a.unmatched_ref = ref.poses.size() - n;
  a.detail = a.same_count ? fmt::format("by scan order, same count ({} poses each)", n)
                          : fmt::format(
                                "by scan order, shorter prefix: the first {} poses (EST has {}, "
                                "REF has {})",
                                n, est.poses.size(), ref.poses.size());
  return a;
}

Association by_timestamp(const Trajectory& est, const Trajectory& ref, double tolerance) {
  Association a;
  a.method = AssociationMethod::kTimestamp;
  const auto& r = ref.poses;
  std::vector<bool> used(r.size(), false);
  for (std::size_t i = 0; i < est.poses.size(); ++i) {
    const double t = est.poses[i].t;
    const auto it = std::lower_bound(r.begin(), r.end(), t,
                                     [](const StampedPose& p, double v) { return p.t < v; });
    const auto hi = static_cast<std::size_t>(it - r.begin());
    // Candidates: the neighbours on both sides, nearest first.
    std::size_t candidates[2];
    std::size_t count = 0;
    if (hi < r.size()) candidates[count++] = hi;
    if (hi > 0) candidates[count++] = hi - 1;
    if (count == 2 && std::abs(r[candidates[1]].t - t) < std::abs(r[candidates[0]].t - t)) {
      std::swap(candidates[0], candidates[1]);
    }
    for (std::size_t c = 0; c < count; ++c) {
      const std::size_t j = candidates[c];
      if (!used[j] && std::abs(r[j].t - t) <= tolerance) {
        used[j] = true;
        a.pairs.push_back({i, j});
        break;
      }
    }
  }
  a.unmatched_est = est.poses.size() - a.pairs.size();
  a.unmatched_ref = ref.poses.size() - a.pairs.size();
  a.detail = fmt::format(
      "by timestamp (nearest within {} s): {} pairs, {} EST and {} REF poses "
      "unmatched",
      tolerance, a.pairs.size(), a.unmatched_est, a.unmatched_ref);
  return a;
}

}  // namespace

Association associate(const Trajectory& est, const Trajectory& ref,
                      const AssociationOptions& options) {
  if (!std::isfinite(options.tolerance) || options.tolerance < 0.0) {
    throw std::invalid_argument(
        fmt::format("association tolerance must be finite and >= 0, got {}", options.tolerance));
  }
  if (options.by_order) return by_order(est, ref);
  auto problem = timestamp_problem(est);
  if (!problem) problem = timestamp_problem(ref);
  if (!problem) return by_timestamp(est, ref, options.tolerance);
  Association a = by_order(est, ref);
  a.notice = "association fell back to scan order: timestamps are not unique and increasing (" +
             *problem + ")";
  return a;
}

}  // namespace sensornet::eval

#include "sensornet/eval/relations.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <optional>
#include <string_view>
#include <utility>

#include "sensornet/geometry/pose2d.hpp"
#include "text_fields.hpp"

namespace sensornet::eval {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// The trajectory's poses ordered by time with unique timestamps: what the binary search
// needs. Indices into Trajectory::poses.
struct TimeIndex {
  std::vector<std::size_t> order;
  std::string notice;
};

TimeIndex index_by_time(const Trajectory& trajectory) {
  const auto& poses = trajectory.poses;
  TimeIndex index;
  index.order.resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) index.order[i] = i;
  std::vector<std::string> notes;
  const auto line_of = [&](std::size_t i) {
    return i < trajectory.lines.size() ? trajectory.lines[i] : i + 1;
  };
  for (std::size_t i = 1; i < poses.size(); ++i) {
    if (poses[i].t < poses[i - 1].t) {
      notes.push_back(
          detail::located(trajectory.name, line_of(i),
                          fmt::format("timestamp {:.6f} is earlier than the one before; sorted the "
                                      "trajectory by time",
                                      poses[i].t)));
      break;
    }
  }
  // Stable, so among equal timestamps the first in the file comes first and is kept.
  std::stable_sort(index.order.begin(), index.order.end(),
                   [&](std::size_t a, std::size_t b) { return poses[a].t < poses[b].t; });
  std::vector<std::size_t> unique;
  unique.reserve(index.order.size());
  std::size_t duplicates = 0;
  std::size_t first_duplicate = 0;
  for (const std::size_t i : index.order) {
    if (!unique.empty() && poses[unique.back()].t == poses[i].t) {
      if (duplicates++ == 0) first_duplicate = i;
      continue;
    }
    unique.push_back(i);
  }
  if (duplicates > 0) {
    notes.push_back(detail::located(
        trajectory.name, line_of(first_duplicate),
        fmt::format("timestamp {:.6f} repeats ({} repeated in all); kept the first pose of each",
                    poses[first_duplicate].t, duplicates)));
  }
  index.order = std::move(unique);
  for (std::size_t n = 0; n < notes.size(); ++n) {
    index.notice += (n == 0 ? "" : "; ") + notes[n];
  }
  return index;
}

// The pose nearest in time to t, if within tolerance (binary search over the index).
std::optional<std::size_t> nearest_pose(const Trajectory& trajectory, const TimeIndex& index,
                                        double t, double tolerance) {
  const auto& poses = trajectory.poses;
  const auto it = std::lower_bound(index.order.begin(), index.order.end(), t,
                                   [&](std::size_t i, double v) { return poses[i].t < v; });
  std::optional<std::size_t> best;
  double best_gap = std::numeric_limits<double>::infinity();
  // The earlier candidate first, so it wins a tie.
  if (it != index.order.begin()) {
    best = *std::prev(it);
    best_gap = t - poses[*best].t;
  }
  if (it != index.order.end() && poses[*it].t - t < best_gap) {
    best = *it;
    best_gap = poses[*it].t - t;
  }
  if (!best || best_gap > tolerance) return std::nullopt;
  return best;
}

Pose2D pose_of(const StampedPose& p) { return {p.x, p.y, p.theta}; }

nlohmann::json stats_json(const ErrorStats& s, const char* unit) {
  const std::string u(unit);
  return {{"abs_mean_" + u, s.abs_mean},
          {"abs_std_" + u, s.abs_std},
          {"sq_mean_" + u + "2", s.sq_mean},
          {"sq_std_" + u + "2", s.sq_std},
          {"min_" + u, s.min},
          {"max_" + u, s.max}};
}

}  // namespace

RelationsFileError::RelationsFileError(std::string file, std::size_t line,
                                       const std::string& message)
    : std::runtime_error(detail::located(file, line, message)),
      file_(std::move(file)),
      line_(line) {}

Relations parse_relations(std::istream& in, const std::string& name) {
  static constexpr std::array<const char*, 8> kFieldNames{"t1", "t2",   "x",     "y",
                                                          "z",  "roll", "pitch", "yaw"};
  Relations relations;
  relations.name = name;
  std::string text;
  std::size_t line_number = 0;
  while (std::getline(in, text)) {
    ++line_number;
    std::array<std::string_view, 8> fields;
    const std::size_t count = detail::split_fields(detail::strip_comment(text), fields);
    if (count == 0) continue;
    // Exactly 8: a line with more is not this format, and guessing which columns are the
    // pose would score the wrong numbers.
    if (count != fields.size()) {
      throw RelationsFileError(
          name, line_number,
          "expected 8 fields (t1 t2 x y z roll pitch yaw), found " + std::to_string(count));
    }
    std::array<double, 8> values{};
    for (std::size_t f = 0; f < fields.size(); ++f) {
      if (!detail::parse_finite(fields[f], values[f])) {
        throw RelationsFileError(name, line_number,
                                 std::string("field ") + std::to_string(f + 1) + " (" +
                                     kFieldNames[f] + ") is not a finite number: '" +
                                     std::string(fields[f]) + "'");
      }
    }
    relations.relations.push_back({values[0], values[1], values[2], values[3], values[7]});
    relations.lines.push_back(line_number);
  }
  if (in.bad()) throw RelationsFileError(name, line_number, "read error");
  if (relations.relations.empty()) throw RelationsFileError(name, 0, "no relations");
  return relations;
}

Relations read_relations(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw RelationsFileError(file.string(), 0, "cannot open");
  return parse_relations(in, file.string());
}

ErrorStats error_stats(std::span<const double> errors) {
  ErrorStats s;
  if (errors.empty()) return s;
  const auto n = static_cast<double>(errors.size());
  double sum = 0.0;
  double sum_sq = 0.0;
  s.min = std::abs(errors.front());
  s.max = s.min;
  for (const double e : errors) {
    sum += std::abs(e);
    sum_sq += e * e;
    s.min = std::min(s.min, std::abs(e));
    s.max = std::max(s.max, std::abs(e));
  }
  s.abs_mean = sum / n;
  s.sq_mean = sum_sq / n;
  if (errors.size() < 2) return s;
  // Two passes (deviations from the mean) rather than sum_sq - n mean^2, which cancels
  // badly when the spread is small against the mean.
  double dev_abs = 0.0;
  double dev_sq = 0.0;
  for (const double e : errors) {
    dev_abs += (std::abs(e) - s.abs_mean) * (std::abs(e) - s.abs_mean);
    dev_sq += (e * e - s.sq_mean) * (e * e - s.sq_mean);
  }
  s.abs_std = std::sqrt(dev_abs / (n - 1.0));
  s.sq_std = std::sqrt(dev_sq / (n - 1.0));
  return s;
}

RelationsEvaluation evaluate_relations(const Trajectory& trajectory, const Relations& relations,
                                       const RelationsOptions& options) {
  if (!std::isfinite(options.tolerance) || options.tolerance < 0.0) {
    throw std::invalid_argument(
        fmt::format("tolerance must be a finite number >= 0, not {}", options.tolerance));
  }
  RelationsEvaluation e;
  e.trajectory_name = trajectory.name;
  e.relations_name = relations.name;
  e.trajectory_poses = trajectory.poses.size();
  e.relations = relations.relations.size();
  e.tolerance = options.tolerance;
  const TimeIndex index = index_by_time(trajectory);
  e.notice = index.notice;

  for (std::size_t r = 0; r < relations.relations.size(); ++r) {
    const Relation& rel = relations.relations[r];
    const auto p1 = nearest_pose(trajectory, index, rel.t1, options.tolerance);
    const auto p2 = nearest_pose(trajectory, index, rel.t2, options.tolerance);
    if (!p1 || !p2) {
      if (e.skipped++ == 0) {
        const std::size_t line = r < relations.lines.size() ? relations.lines[r] : r + 1;
        e.skipped_detail =
            detail::located(relations.name, line,
                            fmt::format("no trajectory pose within {:.3f} s of {} {:.6f}",
                                        options.tolerance, p1 ? "t2" : "t1", p1 ? rel.t2 : rel.t1));
      }
      continue;
    }
    // E = inv(P1)·P2, the estimated motion in the same frame as the relation.
    const Pose2D est =
        geometry::between(pose_of(trajectory.poses[*p1]), pose_of(trajectory.poses[*p2]));
    RelationError err;
    err.relation = r;
    err.pose1 = *p1;
    err.pose2 = *p2;
    err.trans = std::hypot(est.x - rel.x, est.y - rel.y);
    err.rot = std::abs(geometry::wrap_angle(est.theta - rel.yaw));
    e.errors.push_back(err);
  }

  if (e.errors.empty()) {
    const auto [first, last] =
        std::minmax_element(trajectory.poses.begin(), trajectory.poses.end(),
                            [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
    double rel_min = std::numeric_limits<double>::infinity();
    double rel_max = -rel_min;
    for (const Relation& rel : relations.relations) {
      rel_min = std::min({rel_min, rel.t1, rel.t2});
      rel_max = std::max({rel_max, rel.t1, rel.t2});
    }
    throw std::invalid_argument(fmt::format(
        "{} vs {}: none of the {} relations has a trajectory pose within {:.3f} s of both its "
        "timestamps (trajectory {:.6f} .. {:.6f} s, relations {:.6f} .. {:.6f} s); were the "
        "trajectory's timestamps written with too few digits (they must match the relations' "
        "to well within the tolerance)?",
        trajectory.name, relations.name, e.relations, options.tolerance, first->t, last->t, rel_min,
        rel_max));
  }

  std::vector<double> trans;
  std::vector<double> rot_deg;
  trans.reserve(e.errors.size());
  rot_deg.reserve(e.errors.size());
  for (const RelationError& err : e.errors) {
    trans.push_back(err.trans);
    rot_deg.push_back(err.rot * kDeg);
  }
  e.trans = error_stats(trans);
  e.rot = error_stats(rot_deg);
  return e;
}

std::string format_report(const RelationsEvaluation& e) {
  std::string s;
  auto out = std::back_inserter(s);
  fmt::format_to(out, "trajectory  {} ({} poses)\nrelations   {} ({} relations)\n",
                 e.trajectory_name, e.trajectory_poses, e.relations_name, e.relations);
  if (!e.notice.empty()) fmt::format_to(out, "notice      {}\n", e.notice);
  fmt::format_to(out, "relations: {} used, {} skipped (tolerance {:.3f} s)\n", e.used(), e.skipped,
                 e.tolerance);
  if (!e.skipped_detail.empty()) fmt::format_to(out, "first skipped  {}\n", e.skipped_detail);
  const ErrorStats& t = e.trans;
  fmt::format_to(out,
                 "translational error  abs {:.4f} ± {:.4f} m    sq {:.6f} ± {:.6f} m^2   "
                 "min {:.4f}  max {:.4f} m\n",
                 t.abs_mean, t.abs_std, t.sq_mean, t.sq_std, t.min, t.max);
  const ErrorStats& r = e.rot;
  fmt::format_to(out,
                 "rotational error     abs {:.3f} ± {:.3f} deg    sq {:.3f} ± {:.3f} deg^2   "
                 "min {:.3f}  max {:.3f} deg\n",
                 r.abs_mean, r.abs_std, r.sq_mean, r.sq_std, r.min, r.max);
  return s;
}

nlohmann::json to_json(const RelationsEvaluation& e) {
  nlohmann::json j;
  j["trajectory"] = {{"file", e.trajectory_name}, {"poses", e.trajectory_poses}};
  j["relations"] = {{"file", e.relations_name},
                    {"total", e.relations},
                    {"used", e.used()},
                    {"skipped", e.skipped},
                    {"tolerance_s", e.tolerance}};
  if (!e.skipped_detail.empty()) j["relations"]["first_skipped"] = e.skipped_detail;
  if (!e.notice.empty()) j["notice"] = e.notice;
  j["translational"] = stats_json(e.trans, "m");
  j["rotational"] = stats_json(e.rot, "deg");
  return j;
}

}  // namespace sensornet::eval

#include "sensornet/eval/evaluate.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace sensornet::eval {
namespace {

std::vector<StampedPose> pick(const Trajectory& t, const std::vector<PosePair>& pairs, bool est) {
  std::vector<StampedPose> out;
  out.reserve(pairs.size());
  for (const PosePair& p : pairs) out.push_back(t.poses[est ? p.est : p.ref]);
  return out;
}

}  // namespace

TrajEvaluation evaluate(const Trajectory& est, const Trajectory& ref, const EvalOptions& options) {
  for (const std::size_t k : options.rpe_k) {
    if (k == 0) throw std::invalid_argument("RPE step k must be at least 1");
  }
  TrajEvaluation e;
  e.est_name = est.name;
  e.ref_name = ref.name;
  e.est_poses = est.poses.size();
  e.ref_poses = ref.poses.size();
  e.tolerance = options.association.tolerance;
  e.association = associate(est, ref, options.association);
  if (e.association.pairs.empty()) {
    throw std::invalid_argument(
        fmt::format("{} vs {}: no pose pairs ({})", est.name, ref.name, e.association.detail));
  }
  const auto est_paired = pick(est, e.association.pairs, true);
  const auto ref_paired = pick(ref, e.association.pairs, false);
  e.ate = compute_ate(est_paired, ref_paired);
  for (const std::size_t k : options.rpe_k) e.rpe.push_back(compute_rpe(est_paired, ref_paired, k));
  return e;
}

std::string format_report(const TrajEvaluation& e) {
  constexpr double kDeg = 57.29577951308232;
  std::string s;
  auto out = std::back_inserter(s);
  fmt::format_to(out, "EST  {} ({} poses)\nREF  {} ({} poses)\n", e.est_name, e.est_poses,
                 e.ref_name, e.ref_poses);
  fmt::format_to(out, "pairs        {}\nassociation  {}\n", e.association.pairs.size(),
                 e.association.detail);
  if (!e.association.notice.empty()) fmt::format_to(out, "notice       {}\n", e.association.notice);
  const AteResult& a = e.ate;
  fmt::format_to(out, "alignment    rotation {:.4f} deg, translation ({:.4f}, {:.4f}) m\n",
                 a.alignment.theta * kDeg, a.alignment.tx, a.alignment.ty);
  fmt::format_to(out,
                 "ATE          rmse {:.4f} m  mean {:.4f} m  median {:.4f} m  max {:.4f} m\n"
                 "heading      rmse {:.4f} deg  max {:.4f} deg (after alignment)\n"
                 "unaligned    rmse {:.4f} m\n",
                 a.rmse, a.mean, a.median, a.max, a.heading_rmse_deg, a.heading_max_deg,
                 a.unaligned_rmse);
  for (const RpeResult& r : e.rpe) {
    if (r.pairs == 0) {
      fmt::format_to(out, "RPE k={:<4}   no pairs (only {} associated poses)\n", r.k, a.pairs);
      continue;
    }
    fmt::format_to(out,
                   "RPE k={:<4}   {} pairs  trans mean {:.4f} rmse {:.4f} max {:.4f} m  "
                   "rot mean {:.4f} rmse {:.4f} max {:.4f} deg\n",
                   r.k, r.pairs, r.trans_mean, r.trans_rmse, r.trans_max, r.rot_mean_deg,
                   r.rot_rmse_deg, r.rot_max_deg);
  }
  return s;
}

nlohmann::json to_json(const TrajEvaluation& e) {
  constexpr double kDeg = 57.29577951308232;
  nlohmann::json j;
  j["est"] = {{"file", e.est_name}, {"poses", e.est_poses}};
  j["ref"] = {{"file", e.ref_name}, {"poses", e.ref_poses}};
  nlohmann::json assoc = {{"method", to_string(e.association.method)},
                          {"pairs", e.association.pairs.size()},
                          {"unmatched_est", e.association.unmatched_est},
                          {"unmatched_ref", e.association.unmatched_ref},
                          {"detail", e.association.detail},
                          {"fell_back_to_order", !e.association.notice.empty()}};
  if (e.association.method == AssociationMethod::kTimestamp) {
    assoc["tolerance_s"] = e.tolerance;
  } else {
    assoc["same_count"] = e.association.same_count;
  }
  if (!e.association.notice.empty()) assoc["notice"] = e.association.notice;
  j["association"] = assoc;
  const AteResult& a = e.ate;
  j["ate"] = {{"pairs", a.pairs},
              {"rmse_m", a.rmse},
              {"mean_m", a.mean},
              {"median_m", a.median},
              {"max_m", a.max},
              {"heading_rmse_deg", a.heading_rmse_deg},
              {"heading_max_deg", a.heading_max_deg},
              {"unaligned_rmse_m", a.unaligned_rmse},
              {"alignment",
               {{"rotation_deg", a.alignment.theta * kDeg},
                {"tx_m", a.alignment.tx},
                {"ty_m", a.alignment.ty}}}};
  nlohmann::json rpe = nlohmann::json::array();
  for (const RpeResult& r : e.rpe) {
    nlohmann::json item = {{"k", r.k}, {"pairs", r.pairs}};
    if (r.pairs > 0) {
      item["trans_mean_m"] = r.trans_mean;
      item["trans_rmse_m"] = r.trans_rmse;
      item["trans_max_m"] = r.trans_max;
      item["rot_mean_deg"] = r.rot_mean_deg;
      item["rot_rmse_deg"] = r.rot_rmse_deg;
      item["rot_max_deg"] = r.rot_max_deg;
    }
    rpe.push_back(item);
  }
  j["rpe"] = rpe;
  return j;
}

}  // namespace sensornet::eval

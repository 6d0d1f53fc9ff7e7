#pragma once
// One trajectory evaluation: association, ATE and RPE, and its report (text and JSON).

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sensornet/eval/association.hpp"
#include "sensornet/eval/metrics.hpp"
#include "sensornet/eval/trajectory.hpp"

namespace sensornet::eval {

struct EvalOptions {
  AssociationOptions association;
  std::vector<std::size_t> rpe_k{1, 10, 50};
};

struct TrajEvaluation {
  std::string est_name;
  std::string ref_name;
  std::size_t est_poses = 0;
  std::size_t ref_poses = 0;
  double tolerance = 0.0;  // s, as used for timestamp association
  Association association;
  AteResult ate;
  std::vector<RpeResult> rpe;  // one per k, in the order asked
};

// Throws std::invalid_argument when no pose pairs could be made (the message says why)
// or a k is 0.
TrajEvaluation evaluate(const Trajectory& est, const Trajectory& ref,
                        const EvalOptions& options = {});

std::string format_report(const TrajEvaluation& evaluation);
nlohmann::json to_json(const TrajEvaluation& evaluation);

}  // namespace sensornet::eval

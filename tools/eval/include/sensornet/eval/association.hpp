#pragma once
// Pairing the poses of an estimated trajectory (EST) with a reference (REF).
//
// By timestamp when the timestamps of both files are unique and increasing: every EST pose
// takes the nearest REF pose within a tolerance, each REF pose used at most once; EST
// poses without a partner are left out. Otherwise (or when asked) by scan order: pose i
// with pose i, over the whole of both when the counts match, else over the shorter prefix.
// Falling back to scan order is reported in Association::notice, with the reason.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/eval/trajectory.hpp"

namespace sensornet::eval {

enum class AssociationMethod { kTimestamp, kOrder };

const char* to_string(AssociationMethod method) noexcept;  // "timestamp", "order"

struct AssociationOptions {
  double tolerance = 1e-3;  // s, |t_est - t_ref| at most this (timestamp association)
  bool by_order = false;    // pair by scan order even when timestamps would do
};

struct PosePair {
  std::size_t est = 0;  // index into est.poses
  std::size_t ref = 0;  // index into ref.poses
};

struct Association {
  AssociationMethod method = AssociationMethod::kTimestamp;
  std::vector<PosePair> pairs;  // increasing in both est and ref
  // kOrder only: true when both have the same count, false when the shorter prefix is used.
  bool same_count = true;
  std::size_t unmatched_est = 0;  // EST poses in no pair
  std::size_t unmatched_ref = 0;  // REF poses in no pair
  std::string detail;             // one line: how the pairs were made
  std::string notice;             // non-empty when association fell back to scan order: why
};

// Why the timestamps of `trajectory` cannot be used (not unique and increasing), naming
// the file and line of the first offending pose; nullopt when they can.
std::optional<std::string> timestamp_problem(const Trajectory& trajectory);

// Throws std::invalid_argument for a negative or non-finite tolerance.
Association associate(const Trajectory& est, const Trajectory& ref,
                      const AssociationOptions& options = {});

}  // namespace sensornet::eval

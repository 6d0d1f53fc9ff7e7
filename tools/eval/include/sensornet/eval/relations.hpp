#pragma once
// The relation-based metric of the SLAM benchmark of Kümmerle et al. 2009, "On measuring
// the accuracy of SLAM algorithms" (Autonomous Robots 27(4)), scored against its relations
// files (data/benchmark/*.relations).
//
// A relation is the reference motion between two times: the robot's pose at t2 expressed
// in the frame of its pose at t1. The paper scores a trajectory by comparing, for every
// relation, the estimated motion E = inv(P1)·P2 between the trajectory's poses at t1 and t2
// with the reference motion, so only relative displacements count: no alignment is needed,
// and an error made early does not count again at every later pose as it does with ATE.
// The paper's error of a relation is trans() and rot() of δ ⊖ δ* = inv(δ*)·δ; its
// translation is R*^T (t_E - t_ref), so its length is ||t_E - t_ref||. Translation and
// rotation are reported separately (their units differ), each as the mean and standard
// deviation of the absolute and of the squared errors, as in the paper's result tables.

#include <cstddef>
#include <filesystem>
#include <istream>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensornet/eval/trajectory.hpp"

namespace sensornet::eval {

// One line `t1 t2 x y z roll pitch yaw` of a relations file (metres, radians). The
// benchmark is planar: z, roll and pitch are read (they must be numbers) but not used.
struct Relation {
  double t1 = 0.0;   // s
  double t2 = 0.0;   // s
  double x = 0.0;    // m, the pose at t2 in the frame of the pose at t1
  double y = 0.0;    // m
  double yaw = 0.0;  // rad, any range (wrapped where compared)
};

struct Relations {
  std::string name;                 // file name (or the name given to parse_relations)
  std::vector<Relation> relations;  // in file order
  std::vector<std::size_t> lines;   // 1-based source line of each relation
};

// A malformed relations file. what() is "FILE:LINE: message" ("FILE: message" when line()
// is 0, e.g. a file that cannot be opened or holds no relation).
class RelationsFileError : public std::runtime_error {
 public:
  RelationsFileError(std::string file, std::size_t line, const std::string& message);
  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

// Parses relations from a stream; `name` is used in errors. `#` starts a comment, blank
// lines are skipped. Throws RelationsFileError on a line without exactly 8 fields, a field
// that is not a finite number, or no relation at all.
Relations parse_relations(std::istream& in, const std::string& name);

// Reads a relations file (see parse_relations); also throws if it cannot be opened.
Relations read_relations(const std::filesystem::path& file);

// Mean and sample standard deviation (n - 1) of some absolute errors and of their squares,
// as the paper reports them, with their range. The standard deviations are 0 below two
// values (a sample of one has no spread to estimate); everything is 0 for no values.
struct ErrorStats {
  double abs_mean = 0.0;
  double abs_std = 0.0;
  double sq_mean = 0.0;
  double sq_std = 0.0;
  double min = 0.0;
  double max = 0.0;
};

ErrorStats error_stats(std::span<const double> errors);

struct RelationsOptions {
  // s: a relation is scored only when the trajectory has a pose this close in time to both
  // t1 and t2 (the relations' stamps are those of the benchmark's laser scans; a SLAM
  // system's poses are at some of those scans).
  double tolerance = 0.1;
};

// One scored relation.
struct RelationError {
  std::size_t relation = 0;  // index into Relations::relations
  std::size_t pose1 = 0;     // index into Trajectory::poses of the pose taken for t1
  std::size_t pose2 = 0;     // ... and for t2
  double trans = 0.0;        // m, ||t_E - t_ref||
  double rot = 0.0;          // rad, |wrap(yaw_E - yaw_ref)|, in [0, pi]
};

struct RelationsEvaluation {
  std::string trajectory_name;
  std::string relations_name;
  std::size_t trajectory_poses = 0;
  std::size_t relations = 0;          // in the relations file
  double tolerance = 0.0;             // s, as used
  std::vector<RelationError> errors;  // the relations used, in file order
  std::size_t skipped = 0;            // relations without a pose within tolerance at t1 or t2
  std::string skipped_detail;         // the first skipped relation and why ("" if none)
  ErrorStats trans;                   // m (abs), m^2 (sq)
  ErrorStats rot;                     // deg (abs), deg^2 (sq)
  // Non-empty when the trajectory was not sorted by time (it is then sorted, stably) or
  // repeats timestamps (the first pose of each is kept): what was done, with a line number.
  std::string notice;

  std::size_t used() const noexcept { return errors.size(); }
};

// For every relation, takes the trajectory poses nearest in time to t1 and t2 (the earlier
// on a tie) and scores E = inv(P1)·P2 against it. Throws std::invalid_argument for a
// negative or non-finite tolerance, or when no relation could be scored (the message says
// why).
RelationsEvaluation evaluate_relations(const Trajectory& trajectory, const Relations& relations,
                                       const RelationsOptions& options = {});

std::string format_report(const RelationsEvaluation& evaluation);
nlohmann::json to_json(const RelationsEvaluation& evaluation);

}  // namespace sensornet::eval

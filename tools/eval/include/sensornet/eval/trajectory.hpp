#pragma once
// Trajectory files for scoring: one pose per line, `timestamp x y theta` (metres, radians;
// extra trailing columns are ignored, `#` starts a comment, blank lines are skipped).
// This is the format of data/carmen/*-noisy.ref.txt.

#include <cstddef>
#include <filesystem>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sensornet::eval {

struct StampedPose {
  double t = 0.0;      // s
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad, any range (wrapped where compared)
};

struct Trajectory {
  std::string name;                // file name (or the name given to parse_trajectory)
  std::vector<StampedPose> poses;  // in file order
  std::vector<std::size_t> lines;  // 1-based source line of each pose
};

// A malformed trajectory file. what() is "FILE:LINE: message" ("FILE: message" when
// line() is 0, e.g. a file that cannot be opened or holds no pose).
class TrajectoryFileError : public std::runtime_error {
 public:
  TrajectoryFileError(std::string file, std::size_t line, const std::string& message);
  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

// Parses a trajectory from a stream; `name` is used in errors. Throws TrajectoryFileError
// on a line with fewer than 4 fields, a field that is not a finite number, or no pose at all.
Trajectory parse_trajectory(std::istream& in, const std::string& name);

// Reads a trajectory file (see parse_trajectory); also throws if it cannot be opened.
Trajectory read_trajectory(const std::filesystem::path& file);

}  // namespace sensornet::eval

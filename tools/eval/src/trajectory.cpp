#include "sensornet/eval/trajectory.hpp"

#include <array>
#include <fstream>
#include <string_view>
#include <utility>

#include "text_fields.hpp"

namespace sensornet::eval {

TrajectoryFileError::TrajectoryFileError(std::string file, std::size_t line,
                                         const std::string& message)
    : std::runtime_error(detail::located(file, line, message)),
      file_(std::move(file)),
      line_(line) {}

Trajectory parse_trajectory(std::istream& in, const std::string& name) {
  static constexpr std::array<const char*, 4> kFieldNames{"timestamp", "x", "y", "theta"};
  Trajectory trajectory;
  trajectory.name = name;
  std::string text;
  std::size_t line_number = 0;
  while (std::getline(in, text)) {
    ++line_number;
    std::array<std::string_view, 4> fields;
    const std::size_t count = detail::split_fields(detail::strip_comment(text), fields);
    if (count == 0) continue;
    if (count < fields.size()) {
      throw TrajectoryFileError(
          name, line_number,
          "expected 4 fields (timestamp x y theta), found " + std::to_string(count));
    }
    std::array<double, 4> values{};
    for (std::size_t f = 0; f < fields.size(); ++f) {
      const std::string_view field = fields[f];
      if (!detail::parse_finite(field, values[f])) {
        throw TrajectoryFileError(name, line_number,
                                  std::string("field ") + std::to_string(f + 1) + " (" +
                                      kFieldNames[f] + ") is not a finite number: '" +
                                      std::string(field) + "'");
      }
    }
    trajectory.poses.push_back({values[0], values[1], values[2], values[3]});
    trajectory.lines.push_back(line_number);
  }
  if (in.bad()) throw TrajectoryFileError(name, line_number, "read error");
  if (trajectory.poses.empty()) throw TrajectoryFileError(name, 0, "no poses");
  return trajectory;
}

Trajectory read_trajectory(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw TrajectoryFileError(file.string(), 0, "cannot open");
  return parse_trajectory(in, file.string());
}

}  // namespace sensornet::eval

#include "sensornet/eval/trajectory.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>
#include <system_error>
#include <utility>

namespace sensornet::eval {
namespace {

std::string located(const std::string& file, std::size_t line, const std::string& message) {
  return line == 0 ? file + ": " + message : file + ":" + std::to_string(line) + ": " + message;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Splits on whitespace, at most `max` fields (the rest is ignored); returns the count.
template <std::size_t N>
std::size_t split_fields(std::string_view text, std::array<std::string_view, N>& fields) {
  std::size_t count = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_space(text[i])) ++i;
    if (i == text.size()) break;
    const std::size_t start = i;
    while (i < text.size() && !is_space(text[i])) ++i;
    if (count < N) fields[count] = text.substr(start, i - start);
    ++count;
  }
  return count;
}

}  // namespace

TrajectoryFileError::TrajectoryFileError(std::string file, std::size_t line,
                                         const std::string& message)
    : std::runtime_error(located(file, line, message)), file_(std::move(file)), line_(line) {}

Trajectory parse_trajectory(std::istream& in, const std::string& name) {
  static constexpr std::array<const char*, 4> kFieldNames{"timestamp", "x", "y", "theta"};
  Trajectory trajectory;
  trajectory.name = name;
  std::string text;
  std::size_t line_number = 0;
  while (std::getline(in, text)) {
    ++line_number;
    std::string_view line(text);
    if (const auto hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    std::array<std::string_view, 4> fields;
    const std::size_t count = split_fields(line, fields);
    if (count == 0) continue;
    if (count < fields.size()) {
      throw TrajectoryFileError(
          name, line_number,
          "expected 4 fields (timestamp x y theta), found " + std::to_string(count));
    }
    std::array<double, 4> values{};
    for (std::size_t f = 0; f < fields.size(); ++f) {
      const std::string_view field = fields[f];
      const char* end = field.data() + field.size();
      const auto [ptr, ec] = std::from_chars(field.data(), end, values[f]);
      if (ec != std::errc{} || ptr != end || !std::isfinite(values[f])) {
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

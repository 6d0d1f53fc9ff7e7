#pragma once
// What the line-based readers (trajectory.cpp, relations.cpp) share: "FILE:LINE: message",
// comment stripping, whitespace-separated fields and strict finite numbers, so both file
// formats accept and reject the same text.

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <system_error>

namespace sensornet::eval::detail {

inline std::string located(const std::string& file, std::size_t line, const std::string& message) {
  return line == 0 ? file + ": " + message : file + ":" + std::to_string(line) + ": " + message;
}

// The part of a line before its first '#'.
inline std::string_view strip_comment(std::string_view line) {
  const auto hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Splits on whitespace, storing at most N fields (the rest is only counted); returns the
// number of fields on the line.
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

// The whole field as a finite double (from_chars: no locale, no leading '+', no "nan").
inline bool parse_finite(std::string_view field, double& value) {
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  return ec == std::errc{} && ptr == end && std::isfinite(value);
}

}  // namespace sensornet::eval::detail

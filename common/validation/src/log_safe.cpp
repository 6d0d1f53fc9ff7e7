#include "sensornet/validation/log_safe.hpp"

#include <utility>

namespace sensornet::validation {

std::string printable(std::string_view s) {
  std::string out(s.substr(0, kMaxPrintable));
  if (s.size() > kMaxPrintable) out += "...";
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return out;
}

bool FirstSeen::first(std::string_view key, std::string_view tag) {
  if (seen_.size() >= capacity_) return false;
  // printable() leaves no NUL, so the two parts cannot run into each other.
  std::string k = printable(key);
  k += '\0';
  k += tag;
  return seen_.insert(std::move(k)).second;
}

}  // namespace sensornet::validation

#pragma once
// Peer-supplied names (node ids, sensor ids) on their way into a log line or a set kept
// for once-only logging: a hostile peer may send megabyte ids, control characters, or a
// new id on every message. One policy for every node.

#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_set>

namespace sensornet::validation {

// At most kMaxPrintable bytes of `s` (then "..."), control characters as '?'.
inline constexpr std::size_t kMaxPrintable = 64;
std::string printable(std::string_view s);

// Which keys were seen before, remembering at most `capacity`: past it every key reads as
// seen (a peer inventing ids cannot grow the set, and logs at most `capacity` first lines).
// Keys are kept as printable(key), with a `tag` of the caller's own (a reason) beside it.
// Not thread-safe.
class FirstSeen {
 public:
  static constexpr std::size_t kDefaultCapacity = 4096;
  explicit FirstSeen(std::size_t capacity = kDefaultCapacity) : capacity_(capacity) {}
  // True the first time `key` (with `tag`) is offered while there is room.
  bool first(std::string_view key, std::string_view tag = {});
  std::size_t size() const { return seen_.size(); }

 private:
  std::size_t capacity_;
  std::unordered_set<std::string> seen_;
};

}  // namespace sensornet::validation

#include "sensornet/validation/rejection_log.hpp"

#include <spdlog/spdlog.h>

namespace sensornet::validation {
namespace {

// Ids come from peers: a hostile one may be megabytes long.
std::string printable(const std::string& s) {
  constexpr std::size_t kMax = 64;
  std::string out = s.size() > kMax ? s.substr(0, kMax) + "..." : s;
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return out;
}

// Sources to remember for once-only logging; past it every rejection is logged at debug
// only (a peer inventing ids must not grow the set without bound).
constexpr std::size_t kMaxLogged = 4096;

}  // namespace

void RejectionLog::record(const std::string& kind, const std::string& source,
                          const Rejection& rejection) {
  ++total_;
  ++by_reason_[rejection.reason];
  last_ = kind + " from '" + printable(source) + "': " + rejection.detail;
  const bool first =
      logged_.size() < kMaxLogged && logged_.emplace(printable(source), rejection.reason).second;
  if (first) {
    spdlog::warn("rejected {} [{}; further ones from it are counted, logged at debug]", last_,
                 rejection.reason);
  } else {
    spdlog::debug("rejected {} [{}]", last_, rejection.reason);
  }
}

void RejectionLog::append_counters(std::vector<Counter>& counters) const {
  counters.push_back({"rejected_inputs", total_});
  for (const auto& [reason, n] : by_reason_) counters.push_back({"rejected." + reason, n});
}

}  // namespace sensornet::validation

#include "sensornet/validation/rejection_log.hpp"

#include <spdlog/spdlog.h>

#include "sensornet/validation/log_safe.hpp"

namespace sensornet::validation {

void RejectionLog::record(const std::string& kind, const std::string& source,
                          const Rejection& rejection) {
  ++total_;
  ++by_reason_[rejection.reason];
  last_ = kind + " from '" + printable(source) + "': " + rejection.detail;
  const bool first = logged_.first(source, rejection.reason);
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

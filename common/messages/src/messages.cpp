#include <chrono>
#include <cmath>

#include "sensornet/messages/messages.hpp"

namespace sensornet {

Time Time::from_nanoseconds(int64_t ns) {
  constexpr int64_t kNsPerS = 1'000'000'000;
  int64_t sec = ns / kNsPerS;
  int64_t rem = ns % kNsPerS;
  if (rem < 0) {  // keep nanosec in [0, 1e9) for times before the epoch
    rem += kNsPerS;
    --sec;
  }
  return Time{static_cast<int32_t>(sec), static_cast<uint32_t>(rem)};
}

Time Time::from_seconds(double s) { return from_nanoseconds(std::llround(s * 1e9)); }

Time Time::now() {
  return from_nanoseconds(std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count());
}

std::string_view to_string(RegistrationState state) {
  switch (state) {
    case RegistrationState::kUnregistered: return "unregistered";
    case RegistrationState::kSearching: return "searching";
    case RegistrationState::kLocked: return "locked";
    case RegistrationState::kDisplaced: return "displaced";
  }
  return "invalid";
}

std::string_view to_string(HealthLevel level) {
  switch (level) {
    case HealthLevel::kOk: return "ok";
    case HealthLevel::kWarn: return "warn";
    case HealthLevel::kError: return "error";
  }
  return "invalid";
}

}  // namespace sensornet

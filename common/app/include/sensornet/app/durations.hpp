#pragma once
// Seconds and rates from configs as steady-clock durations (for pacing loops).

#include <chrono>

namespace sensornet::app {

inline std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

// The period of a rate in Hz (> 0).
inline std::chrono::steady_clock::duration period(double hz) { return seconds(1.0 / hz); }

}  // namespace sensornet::app

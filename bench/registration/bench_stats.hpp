#pragma once
// What the registration benches both report: process CPU time and medians.

#include <time.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace sensornet::bench {

// Process CPU time (s): includes every thread, so a search split over two threads counts
// both.
inline double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace sensornet::bench

// The wire codec (common/messages, cdr.hpp) on arbitrary payloads: the first byte picks the
// type, the rest is the payload. A payload either decodes or throws cdr::DecodeError; one that
// decodes must encode back to a payload that decodes to the same message (NaNs aside, compared
// as bytes).

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "sensornet/messages/cdr.hpp"

namespace {

template <class T>
void round_trip(std::span<const uint8_t> payload) {
  T m;
  try {
    m = sensornet::cdr::decode<T>(payload);
  } catch (const sensornet::cdr::DecodeError&) {
    return;
  }
  const std::vector<uint8_t> again = sensornet::cdr::encode(m);
  const T back = sensornet::cdr::decode<T>(again);
  if (sensornet::cdr::encode(back) != again) {
    std::fprintf(stderr, "cdr: a decoded message does not encode back to the same bytes\n");
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::span<const uint8_t> payload(data + 1, size - 1);
  switch (data[0] % 9) {
    case 0: round_trip<sensornet::LaserScan>(payload); break;
    case 1: round_trip<sensornet::OccupancyGrid>(payload); break;
    case 2: round_trip<sensornet::Odometry>(payload); break;
    case 3: round_trip<sensornet::RobotPose>(payload); break;
    case 4: round_trip<sensornet::Trajectory>(payload); break;
    case 5: round_trip<sensornet::SensorPoseEstimate>(payload); break;
    case 6: round_trip<sensornet::NodeStatus>(payload); break;
    case 7: round_trip<sensornet::MotionEvent>(payload); break;
    default: round_trip<sensornet::RobotGraph>(payload); break;
  }
  return 0;
}

#pragma once
// The wire bytes of every topic type, without DDS: XCDR1 little-endian with the 4-byte
// encapsulation header (00 01 00 00), exactly what a Fast DDS or Cyclone DDS writer puts
// in a DATA submessage for these @final types (OMG DDS-XTypes 1.3, 7.4.3.4 "XCDR1").
// Recordings carry these bytes; offline runs and the replay tool decode them.
//
//   std::vector<uint8_t> bytes = cdr::encode(scan);
//   LaserScan back = cdr::decode<LaserScan>(bytes);   // throws cdr::DecodeError

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensornet/messages/messages.hpp"

namespace sensornet::cdr {

// A payload that is not a valid encoding of the type; what() names the type, the field
// and the byte offset.
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::vector<uint8_t> encode(const LaserScan& m);
std::vector<uint8_t> encode(const OccupancyGrid& m);
std::vector<uint8_t> encode(const Odometry& m);
std::vector<uint8_t> encode(const RobotPose& m);
std::vector<uint8_t> encode(const Trajectory& m);
std::vector<uint8_t> encode(const SensorPoseEstimate& m);
std::vector<uint8_t> encode(const NodeStatus& m);
std::vector<uint8_t> encode(const MotionEvent& m);
std::vector<uint8_t> encode(const RobotGraph& m);

// Accepts both byte orders (CDR_BE 00 00, CDR_LE 00 01) and up to 3 bytes of trailing
// padding (Cyclone pads payloads to 4 bytes); anything else left over is an error.
template <class T>
T decode(std::span<const uint8_t> payload);

}  // namespace sensornet::cdr

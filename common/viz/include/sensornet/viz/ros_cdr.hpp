#pragma once
// ROS 2's wire format for its message types: XCDR1 little-endian after the 4-byte
// encapsulation header 00 01 00 00, every primitive aligned to its size counted from the end
// of that header, strings as length (with the NUL) + bytes + NUL, sequences as a uint32
// count + elements (OMG DDS-XTypes 1.3, 7.4.3.4; what rmw_fastrtps and rmw_cyclonedds send).

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace sensornet::viz {

class CdrWriter {
 public:
  CdrWriter();

  void u8(uint8_t v) { put(v); }
  void i8(int8_t v) { put(v); }
  void boolean(bool v) { put(static_cast<uint8_t>(v ? 1 : 0)); }
  void u32(uint32_t v) { put(v); }
  void i32(int32_t v) { put(v); }
  void f32(float v) { put(v); }
  void f64(double v) { put(v); }
  void string(std::string_view s);
  // A sequence's length; its elements follow.
  void count(std::size_t n);
  // Sequences of primitives, in one copy.
  void f32s(std::span<const float> v);
  void i8s(std::span<const int8_t> v);

  std::vector<uint8_t> take() { return std::move(out_); }

 private:
  template <class P>
  void put(P v);
  void align(std::size_t n);

  std::vector<uint8_t> out_;
};

}  // namespace sensornet::viz

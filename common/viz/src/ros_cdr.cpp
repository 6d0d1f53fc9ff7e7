#include "sensornet/viz/ros_cdr.hpp"

#include <bit>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace sensornet::viz {
namespace {
constexpr std::size_t kHeaderBytes = 4;
static_assert(std::endian::native == std::endian::little,
              "ROS 2 CDR is written little-endian by copying host bytes");
}  // namespace

CdrWriter::CdrWriter() : out_{0x00, 0x01, 0x00, 0x00} {}  // CDR_LE, no options

void CdrWriter::align(std::size_t n) {
  while ((out_.size() - kHeaderBytes) % n != 0) out_.push_back(0);
}

template <class P>
void CdrWriter::put(P v) {
  align(sizeof(P));
  uint8_t b[sizeof(P)];
  std::memcpy(b, &v, sizeof(P));
  out_.insert(out_.end(), b, b + sizeof(P));
}

// The primitives the header's inline members put.
template void CdrWriter::put(uint8_t);
template void CdrWriter::put(int8_t);
template void CdrWriter::put(uint32_t);
template void CdrWriter::put(int32_t);
template void CdrWriter::put(float);
template void CdrWriter::put(double);

void CdrWriter::count(std::size_t n) {
  if (n > std::numeric_limits<uint32_t>::max())
    throw std::length_error("CDR sequence of " + std::to_string(n) + " elements");
  u32(static_cast<uint32_t>(n));
}

void CdrWriter::string(std::string_view s) {
  count(s.size() + 1);
  out_.insert(out_.end(), s.begin(), s.end());
  out_.push_back(0);
}

void CdrWriter::f32s(std::span<const float> v) {
  count(v.size());
  if (v.empty()) return;
  align(sizeof(float));
  const auto* b = reinterpret_cast<const uint8_t*>(v.data());
  out_.insert(out_.end(), b, b + v.size_bytes());
}

void CdrWriter::i8s(std::span<const int8_t> v) {
  count(v.size());
  const auto* b = reinterpret_cast<const uint8_t*>(v.data());
  out_.insert(out_.end(), b, b + v.size_bytes());
}

}  // namespace sensornet::viz

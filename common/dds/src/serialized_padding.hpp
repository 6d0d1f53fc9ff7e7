#pragma once
// A serialized sample on the wire is a whole number of 4-byte words: RTPS gives the reader
// the submessage's length, so a sample of 37 bytes arrives as 40. The encapsulation header's
// options say how many of the last bytes are padding (DDS-XTypes 1.3, 7.6.3.1.2: the two low
// bits of its last byte), so the writer pads and says so, and the reader takes the padding off
// again: a SerializedSample arrives as it was written. Readers that ignore the options (ROS 2's
// own deserializers) see at most three zero bytes after the message, which CDR never reads.

#include <cstdint>
#include <cstring>
#include <vector>

namespace sensornet::dds::detail {

inline std::size_t wire_padding(std::size_t size) { return size < 4 ? 0 : (4 - size % 4) % 4; }

// The padding's zeros after `size` bytes at `out`, and their count in the header's options.
inline void pad_in_place(uint8_t* out, std::size_t size, std::size_t pad) {
  if (pad == 0) return;
  std::memset(out + size, 0, pad);
  out[3] = static_cast<uint8_t>((out[3] & ~0x03u) | pad);
}

// `bytes`, padded, into `out` (room for bytes.size() + wire_padding(bytes.size())); returns
// the length written.
inline std::size_t write_padded(const std::vector<uint8_t>& bytes, uint8_t* out) {
  const std::size_t pad = wire_padding(bytes.size());
  std::memcpy(out, bytes.data(), bytes.size());
  pad_in_place(out, bytes.size(), pad);
  return bytes.size() + pad;
}

inline std::vector<uint8_t> pad_for_wire(const std::vector<uint8_t>& bytes) {
  const std::size_t pad = wire_padding(bytes.size());
  std::vector<uint8_t> out;
  out.reserve(bytes.size() + pad);  // one copy, no growth
  out.assign(bytes.begin(), bytes.end());
  out.resize(bytes.size() + pad);
  pad_in_place(out.data(), bytes.size(), pad);
  return out;
}

inline void unpad_from_wire(std::vector<uint8_t>& bytes) {
  if (bytes.size() < 4) return;
  const std::size_t pad = bytes[3] & 0x03u;
  if (pad == 0 || bytes.size() < 4 + pad) return;
  bytes.resize(bytes.size() - pad);
  bytes[3] = static_cast<uint8_t>(bytes[3] & ~0x03u);
}

}  // namespace sensornet::dds::detail

// The SCIP 2.0 codec (common/lidar, scip_codec.hpp) on an arbitrary byte stream from the
// device. The input: an options byte (encoding, expected value count), a byte seeding the
// chunk sizes, the command echo waited for up to the first LF, then the stream, which arrives
// in chunks of 1..64 bytes. Every frame the splitter returns goes
// through the response, field and scan-body parsers.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "sensornet/lidar/scip_codec.hpp"

namespace scip = sensornet::lidar::scip;

namespace {

void parse_frame(const scip::FrameSplitter::Frame& frame, scip::Encoding encoding,
                 std::size_t expected) {
  if (frame.lines.size() > scip::FrameSplitter::kMaxFrameLines + 1) {
    std::fprintf(stderr, "scip: a frame of %zu lines\n", frame.lines.size());
    std::abort();
  }
  for (const std::string& line : frame.lines) {
    (void)scip::check_line(line);
    (void)scip::parse_field(line);
    (void)scip::parse_status(line);
    (void)scip::parse_scan_echo(line);
  }
  std::string error;
  const auto response = scip::parse_response(frame.lines, error);
  if (!response) return;
  (void)scip::parse_fields(response->body, error);
  if (const auto scan = scip::parse_scan_body(response->body, encoding, expected, error)) {
    // What parses re-encodes to a body that parses to the same values.
    const auto body = scip::build_scan_body(scan->timestamp_ms, scan->values, encoding);
    const auto again = scip::parse_scan_body(body, encoding, scan->values.size(), error);
    if (!again || again->values != scan->values || again->timestamp_ms != scan->timestamp_ms) {
      std::fprintf(stderr, "scip: a parsed scan body does not survive build_scan_body\n");
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // [options byte][chunk byte] echo LF stream...
  sensornet::fuzz::Bytes in(data, size);
  const uint8_t options = in.byte();
  uint32_t chunk_state = in.byte();
  const auto encoding = (options & 1) != 0 ? scip::Encoding::kTwoChar : scip::Encoding::kThreeChar;
  const std::size_t expected = (options & 2) != 0 ? 0 : static_cast<std::size_t>(options >> 2) * 8;
  const auto rest = in.rest();
  const std::string_view text(reinterpret_cast<const char*>(rest.data()), rest.size());
  const std::size_t lf = text.find('\n');
  const std::string echo(text.substr(0, lf));
  std::string_view stream = lf == std::string_view::npos ? std::string_view() : text.substr(lf + 1);
  (void)scip::parse_scan_echo(echo);
  (void)scip::decode(echo.substr(0, 4));
  (void)scip::decode_values(echo, scip::chars_per_value(encoding));

  scip::FrameSplitter frames;
  frames.expect(echo);
  while (!stream.empty()) {
    // Chunks of 1..64 bytes, as reads from a serial port return them.
    chunk_state = chunk_state * 1103515245U + 12345U;
    const std::size_t n = std::min<std::size_t>(stream.size(), 1 + (chunk_state >> 16) % 64);
    frames.feed(stream.substr(0, n));
    stream.remove_prefix(n);
    while (const auto frame = frames.next()) parse_frame(*frame, encoding, expected);
    (void)frames.take_resyncs();
  }
  return 0;
}

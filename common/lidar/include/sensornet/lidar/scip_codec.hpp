#pragma once
// SCIP 2.0 codec (Hokuyo "URG Series Communication Protocol Specification SCIP 2.0"):
// pure functions and small stream splitters, testable without a device.
//
// Wire format reminders:
//  - A command is ASCII terminated by LF (the device also accepts CR).
//  - A response is: the echo of the command, a status line (2 chars + sum), zero or more
//    body lines, and an empty line. Lines end with LF; CR/LF is tolerated.
//  - Every body line ends with a sum char: ((sum of the line's data bytes) & 0x3F) + 0x30.
//    For "KEY:VALUE;s" lines (VV, PP, II) the data is "KEY:VALUE" (the ';' is excluded).
//  - Values are encoded in 6-bit groups, one per char, char = group + 0x30, big-endian:
//    2 chars (12 bits, MS/GS), 3 chars (18 bits, MD/GD), 4 chars (24 bits, timestamps).
//  - Scan data is cut into lines of at most 64 chars (+ sum); the lines are concatenated
//    before decoding, so one value may straddle two lines.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sensornet::lidar::scip {

inline constexpr std::size_t kMaxDataLineChars = 64;  // data chars per line, sum excluded

// Sum char of `data`: ((sum of bytes) & 0x3F) + 0x30.
char checksum(std::string_view data) noexcept;
// `line` is data followed by its sum char. False for an empty line.
bool check_line(std::string_view line) noexcept;
// data + checksum(data).
std::string with_checksum(std::string_view data);

// Decodes 1..4 SCIP chars (each in 0x30..0x6F). std::nullopt on a bad char or width.
std::optional<uint32_t> decode(std::string_view chars) noexcept;
// Encodes the low 6*width bits of `value` in `width` (1..4) chars.
std::string encode(uint32_t value, std::size_t width);
// Decodes concatenated values of `width` chars each. std::nullopt on a bad char or when
// the length is not a multiple of width.
std::optional<std::vector<uint32_t>> decode_values(std::string_view data, std::size_t width);

enum class Encoding : uint8_t { kTwoChar = 2, kThreeChar = 3 };
inline constexpr std::size_t chars_per_value(Encoding e) { return static_cast<std::size_t>(e); }

// Parameters of MD/MS (continuous) and GD/GS (single) scan commands.
struct ScanRequest {
  int start_step = 0;
  int end_step = 0;
  int cluster = 1;   // 0..99 (0 behaves as 1)
  int interval = 0;  // MD/MS only: scans skipped between transmitted scans, 0..9
  int scans = 0;     // MD/MS only: number of scans, 0 = unlimited, 0..99
  Encoding encoding = Encoding::kThreeChar;
};
// Number of values a scan request yields: ceil((end - start + 1) / cluster).
std::size_t value_count(const ScanRequest& r) noexcept;

// "MD" (or "MS") + start(4) + end(4) + cluster(2) + interval(1) + scans(2) + LF.
// Throws std::invalid_argument when a field does not fit.
std::string continuous_command(const ScanRequest& r);
// "GD" (or "GS") + start(4) + end(4) + cluster(2) + LF.
std::string single_command(const ScanRequest& r);

// Parses the echo of a scan command (MD/MS/GD/GS, optional ";tag" ignored).
struct ScanEcho {
  std::string command;  // "MD", "MS", "GD" or "GS"
  ScanRequest request;  // for MD/MS, `scans` holds the remaining-scans field
};
std::optional<ScanEcho> parse_scan_echo(std::string_view echo);

// Splits a byte stream into lines. The LF is removed, and a CR right before it.
class LineSplitter {
 public:
  void feed(std::string_view bytes) { buffer_.append(bytes); }
  std::optional<std::string> next_line();
  std::size_t pending_bytes() const { return buffer_.size() - pos_; }
  void clear() {
    buffer_.clear();
    pos_ = 0;
  }

 private:
  std::string buffer_;
  std::size_t pos_ = 0;
};

// Groups lines into responses: from a line ending with the expected echo to the empty
// line. Lines before an echo are garbage: skipping them counts one resync (also when the
// echo is preceded by garbage on its own line). A frame interrupted by the next echo (the
// device restarted a line mid-frame) is returned with `truncated` set.
class FrameSplitter {
 public:
  struct Frame {
    std::vector<std::string> lines;  // echo first (garbage prefix removed), terminator excluded
    bool truncated = false;
  };

  // Waits for `echo` (a command line without its LF) from now on; buffered bytes are kept.
  void expect(std::string echo);
  void feed(std::string_view bytes) { lines_.feed(bytes); }
  std::optional<Frame> next();
  // Resyncs since the last call.
  uint64_t take_resyncs() { return std::exchange(resyncs_, 0); }
  // Drops buffered bytes and any partial frame (a new device).
  void reset();

  static constexpr std::size_t kMaxFrameLines = 4096;
  static constexpr std::size_t kMaxPendingBytes = 16384;  // longest run without a LF kept

 private:
  bool is_echo(std::string_view line) const;

  LineSplitter lines_;
  std::string echo_;
  std::vector<std::string> frame_;
  bool in_frame_ = false;
  bool garbage_ = false;
  uint64_t resyncs_ = 0;
};

// A response split into its parts.
struct Response {
  std::string echo;
  std::string status;             // 2 chars (1 for a SCIP 1.1 style "0")
  std::vector<std::string> body;  // lines after the status, still with their sum char
};

// Checks the status line ("00P" → "00"). A 1-char status (SCIP 1.1) is accepted as is.
std::optional<std::string> parse_status(std::string_view line);
// lines: echo, status, body (terminator excluded). On failure returns nullopt and sets error.
std::optional<Response> parse_response(std::span<const std::string> lines, std::string& error);

// "KEY:VALUE;s" with a valid sum → {KEY, VALUE}. The sum is taken over "KEY:VALUE"; a sum
// that also covers the ';' (seen on some firmware) is accepted too.
std::optional<std::pair<std::string, std::string>> parse_field(std::string_view line);
// All fields of a VV/PP/II body; on a bad line returns nullopt and sets error.
std::optional<std::vector<std::pair<std::string, std::string>>> parse_fields(
    std::span<const std::string> body, std::string& error);

// Body of a scan data response (GD/GS answer, or an MD/MS "99" frame): the timestamp line
// (4 chars + sum) followed by data lines (≤ 64 chars + sum each).
struct ScanData {
  uint32_t timestamp_ms = 0;  // device clock, 24 bits, wraps every ~4.66 h
  std::vector<uint32_t> values;
};
// expected_values: 0 accepts any count. On failure returns nullopt and sets error.
std::optional<ScanData> parse_scan_body(std::span<const std::string> body, Encoding encoding,
                                        std::size_t expected_values, std::string& error);

// Builds body lines for scan data (used by emulators and tests): the timestamp line and
// the data cut into ≤ 64-char lines, each with its sum.
std::vector<std::string> build_scan_body(uint32_t timestamp_ms, std::span<const uint32_t> values,
                                         Encoding encoding);

}  // namespace sensornet::lidar::scip

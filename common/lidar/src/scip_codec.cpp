#include "sensornet/lidar/scip_codec.hpp"

#include <charconv>
#include <stdexcept>

namespace sensornet::lidar::scip {
namespace {

constexpr unsigned char kCharBase = 0x30;
constexpr unsigned char kCharMax = 0x30 + 0x3F;

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

std::optional<int> parse_int(std::string_view s) {
  if (!all_digits(s)) return std::nullopt;
  int v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string digits(int value, int width, const char* what) {
  int limit = 1;
  for (int i = 0; i < width; ++i) limit *= 10;
  if (value < 0 || value >= limit) {
    throw std::invalid_argument(std::string("SCIP command: ") + what + " " + std::to_string(value) +
                                " does not fit in " + std::to_string(width) + " digits");
  }
  std::string out = std::to_string(value);
  return std::string(static_cast<std::size_t>(width) - out.size(), '0') + out;
}

}  // namespace

char checksum(std::string_view data) noexcept {
  unsigned sum = 0;
  for (char c : data) sum += static_cast<unsigned char>(c);
  return static_cast<char>((sum & 0x3FU) + kCharBase);
}

bool check_line(std::string_view line) noexcept {
  if (line.empty()) return false;
  return checksum(line.substr(0, line.size() - 1)) == line.back();
}

std::string with_checksum(std::string_view data) {
  std::string out(data);
  out.push_back(checksum(data));
  return out;
}

std::optional<uint32_t> decode(std::string_view chars) noexcept {
  if (chars.empty() || chars.size() > 4) return std::nullopt;
  uint32_t value = 0;
  for (char c : chars) {
    auto u = static_cast<unsigned char>(c);
    if (u < kCharBase || u > kCharMax) return std::nullopt;
    value = (value << 6U) | static_cast<uint32_t>(u - kCharBase);
  }
  return value;
}

std::string encode(uint32_t value, std::size_t width) {
  if (width == 0 || width > 4) throw std::invalid_argument("SCIP encode: width must be 1..4");
  std::string out(width, '0');
  for (std::size_t i = 0; i < width; ++i) {
    out[width - 1 - i] = static_cast<char>((value & 0x3FU) + kCharBase);
    value >>= 6U;
  }
  return out;
}

std::optional<std::vector<uint32_t>> decode_values(std::string_view data, std::size_t width) {
  if (width == 0 || width > 4 || data.size() % width != 0) return std::nullopt;
  std::vector<uint32_t> values;
  values.reserve(data.size() / width);
  for (std::size_t i = 0; i < data.size(); i += width) {
    auto v = decode(data.substr(i, width));
    if (!v) return std::nullopt;
    values.push_back(*v);
  }
  return values;
}

std::size_t value_count(const ScanRequest& r) noexcept {
  if (r.end_step < r.start_step) return 0;
  const int cluster = r.cluster <= 0 ? 1 : r.cluster;
  const int steps = r.end_step - r.start_step + 1;
  return static_cast<std::size_t>((steps + cluster - 1) / cluster);
}

std::string continuous_command(const ScanRequest& r) {
  const char* name = r.encoding == Encoding::kTwoChar ? "MS" : "MD";
  return std::string(name) + digits(r.start_step, 4, "start step") +
         digits(r.end_step, 4, "end step") + digits(r.cluster, 2, "cluster count") +
         digits(r.interval, 1, "scan interval") + digits(r.scans, 2, "number of scans") + "\n";
}

std::string single_command(const ScanRequest& r) {
  const char* name = r.encoding == Encoding::kTwoChar ? "GS" : "GD";
  return std::string(name) + digits(r.start_step, 4, "start step") +
         digits(r.end_step, 4, "end step") + digits(r.cluster, 2, "cluster count") + "\n";
}

std::optional<ScanEcho> parse_scan_echo(std::string_view echo) {
  if (auto semi = echo.find(';'); semi != std::string_view::npos) echo = echo.substr(0, semi);
  if (echo.size() < 2) return std::nullopt;
  ScanEcho out;
  out.command = std::string(echo.substr(0, 2));
  const bool continuous = out.command == "MD" || out.command == "MS";
  const bool single = out.command == "GD" || out.command == "GS";
  if (!continuous && !single) return std::nullopt;
  if (echo.size() != (continuous ? 15U : 12U)) return std::nullopt;
  out.request.encoding = out.command[1] == 'S' ? Encoding::kTwoChar : Encoding::kThreeChar;
  auto start = parse_int(echo.substr(2, 4));
  auto end = parse_int(echo.substr(6, 4));
  auto cluster = parse_int(echo.substr(10, 2));
  if (!start || !end || !cluster) return std::nullopt;
  out.request.start_step = *start;
  out.request.end_step = *end;
  out.request.cluster = *cluster;
  if (continuous) {
    auto interval = parse_int(echo.substr(12, 1));
    auto scans = parse_int(echo.substr(13, 2));
    if (!interval || !scans) return std::nullopt;
    out.request.interval = *interval;
    out.request.scans = *scans;
  }
  return out;
}

std::optional<std::string> LineSplitter::next_line() {
  const auto lf = buffer_.find('\n', pos_);
  if (lf == std::string::npos) {
    // Keep the buffer compact: drop consumed bytes once they dominate.
    if (pos_ > 0 && pos_ >= buffer_.size() / 2) {
      buffer_.erase(0, pos_);
      pos_ = 0;
    }
    return std::nullopt;
  }
  std::size_t end = lf;
  if (end > pos_ && buffer_[end - 1] == '\r') --end;
  std::string line = buffer_.substr(pos_, end - pos_);
  pos_ = lf + 1;
  if (pos_ == buffer_.size()) {
    buffer_.clear();
    pos_ = 0;
  }
  return line;
}

void FrameSplitter::expect(std::string echo) {
  echo_ = std::move(echo);
  frame_.clear();
  in_frame_ = false;
  garbage_ = false;
}

void FrameSplitter::reset() {
  lines_.clear();
  frame_.clear();
  in_frame_ = false;
  garbage_ = false;
}

bool FrameSplitter::is_echo(std::string_view line) const {
  return !echo_.empty() && line.size() >= echo_.size() &&
         line.substr(line.size() - echo_.size()) == echo_;
}

std::optional<FrameSplitter::Frame> FrameSplitter::next() {
  while (auto line = lines_.next_line()) {
    if (!in_frame_) {
      if (is_echo(*line)) {
        if (garbage_ || line->size() > echo_.size()) ++resyncs_;
        garbage_ = false;
        in_frame_ = true;
        frame_.clear();
        frame_.push_back(echo_);
      } else if (!line->empty()) {
        garbage_ = true;
      }
      continue;
    }
    if (line->empty()) {
      in_frame_ = false;
      return Frame{std::exchange(frame_, {}), false};
    }
    // A full data line that happens to end with the echo is data; anything else ending
    // with the echo means the previous frame was cut short.
    const bool full_data_line = line->size() == kMaxDataLineChars + 1 && check_line(*line);
    if (is_echo(*line) && !full_data_line) {
      Frame cut{std::exchange(frame_, {}), true};
      frame_.push_back(echo_);
      return cut;
    }
    frame_.push_back(std::move(*line));
    if (frame_.size() > kMaxFrameLines) {
      in_frame_ = false;
      return Frame{std::exchange(frame_, {}), true};
    }
  }
  // A run of bytes without any LF (noise on the line): drop it rather than grow.
  if (lines_.pending_bytes() > kMaxPendingBytes) {
    lines_.clear();
    garbage_ = true;
    if (in_frame_) {
      in_frame_ = false;
      return Frame{std::exchange(frame_, {}), true};
    }
  }
  return std::nullopt;
}

std::optional<std::string> parse_status(std::string_view line) {
  if (line.size() == 1) return std::string(line);
  if (line.size() != 3 || !check_line(line)) return std::nullopt;
  return std::string(line.substr(0, 2));
}

std::optional<Response> parse_response(std::span<const std::string> lines, std::string& error) {
  if (lines.empty()) {
    error = "empty response";
    return std::nullopt;
  }
  if (lines.size() < 2) {
    error = "response '" + lines[0] + "' has no status line";
    return std::nullopt;
  }
  auto status = parse_status(lines[1]);
  if (!status) {
    error = "response '" + lines[0] + "' has a bad status line '" + lines[1] + "'";
    return std::nullopt;
  }
  Response r;
  r.echo = lines[0];
  r.status = std::move(*status);
  r.body.assign(lines.begin() + 2, lines.end());
  return r;
}

std::optional<std::pair<std::string, std::string>> parse_field(std::string_view line) {
  if (line.size() < 3) return std::nullopt;
  const auto colon = line.find(':');
  const std::size_t semi = line.size() - 2;
  if (colon == std::string_view::npos || colon == 0 || colon > semi || line[semi] != ';') {
    return std::nullopt;
  }
  const char sum = line.back();
  if (checksum(line.substr(0, semi)) != sum && checksum(line.substr(0, semi + 1)) != sum) {
    return std::nullopt;
  }
  return std::pair{std::string(line.substr(0, colon)),
                   std::string(line.substr(colon + 1, semi - colon - 1))};
}

std::optional<std::vector<std::pair<std::string, std::string>>> parse_fields(
    std::span<const std::string> body, std::string& error) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& line : body) {
    auto f = parse_field(line);
    if (!f) {
      error = "bad field line '" + line + "'";
      return std::nullopt;
    }
    out.push_back(std::move(*f));
  }
  return out;
}

std::optional<ScanData> parse_scan_body(std::span<const std::string> body, Encoding encoding,
                                        std::size_t expected_values, std::string& error) {
  if (body.empty()) {
    error = "scan data without a timestamp line";
    return std::nullopt;
  }
  const std::string& stamp = body[0];
  if (stamp.size() != 5 || !check_line(stamp)) {
    error = "bad timestamp line '" + stamp + "'";
    return std::nullopt;
  }
  ScanData out;
  const auto timestamp = decode(std::string_view(stamp).substr(0, 4));
  if (!timestamp) {
    error = "bad timestamp chars '" + stamp + "'";
    return std::nullopt;
  }
  out.timestamp_ms = *timestamp;
  std::string data;
  data.reserve((body.size() - 1) * kMaxDataLineChars);
  for (std::size_t i = 1; i < body.size(); ++i) {
    const std::string& line = body[i];
    if (line.size() < 2 || line.size() > kMaxDataLineChars + 1) {
      error = "data line " + std::to_string(i) + " has " + std::to_string(line.size()) + " chars";
      return std::nullopt;
    }
    if (!check_line(line)) {
      error = "data line " + std::to_string(i) + " fails its sum";
      return std::nullopt;
    }
    // Only the last line may be short.
    if (line.size() != kMaxDataLineChars + 1 && i + 1 != body.size()) {
      error = "short data line " + std::to_string(i) + " before the end of the frame";
      return std::nullopt;
    }
    data.append(line, 0, line.size() - 1);
  }
  const std::size_t width = chars_per_value(encoding);
  if (data.size() % width != 0) {
    error =
        std::to_string(data.size()) + " data chars are not a multiple of " + std::to_string(width);
    return std::nullopt;
  }
  auto values = decode_values(data, width);
  if (!values) {
    error = "data chars out of the SCIP range";
    return std::nullopt;
  }
  if (expected_values != 0 && values->size() != expected_values) {
    error = "got " + std::to_string(values->size()) + " values, expected " +
            std::to_string(expected_values);
    return std::nullopt;
  }
  out.values = std::move(*values);
  return out;
}

std::vector<std::string> build_scan_body(uint32_t timestamp_ms, std::span<const uint32_t> values,
                                         Encoding encoding) {
  std::vector<std::string> lines;
  lines.push_back(with_checksum(encode(timestamp_ms, 4)));
  const std::size_t width = chars_per_value(encoding);
  std::string data;
  data.reserve(values.size() * width);
  for (uint32_t v : values) data += encode(v, width);
  for (std::size_t i = 0; i < data.size(); i += kMaxDataLineChars) {
    lines.push_back(with_checksum(std::string_view(data).substr(i, kMaxDataLineChars)));
  }
  return lines;
}

}  // namespace sensornet::lidar::scip

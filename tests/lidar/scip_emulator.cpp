#include "scip_emulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace sensornet::lidar::testing {
namespace {

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), "ScipEmulator: " + what);
}

std::string field(const std::string& key, const std::string& value) {
  const std::string data = key + ":" + value;
  return data + ";" + scip::checksum(data);
}

std::string encode_time(uint32_t ms) { return scip::encode(ms & 0xFFFFFFU, 4); }

}  // namespace

ScipEmulator::ScipEmulator(std::filesystem::path link, RangeFn ranges, EmulatorOptions options)
    : link_(std::move(link)), ranges_(std::move(ranges)), options_(std::move(options)) {
  device_time_ms_ = options_.start_time_ms;
  std::array<int, 2> pipe_fds{};
  if (::pipe2(pipe_fds.data(), O_CLOEXEC | O_NONBLOCK) != 0) throw_errno("pipe2");
  wake_read_ = pipe_fds[0];
  wake_write_ = pipe_fds[1];
  {
    std::lock_guard lock(mutex_);
    open_pty();
  }
  thread_ = std::thread([this] { run(); });
}

ScipEmulator::~ScipEmulator() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  close_pty();
  ::close(wake_read_);
  ::close(wake_write_);
}

void ScipEmulator::open_pty() {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master < 0) throw_errno("posix_openpt");
  std::array<char, 128> name{};
  if (::grantpt(master) != 0 || ::unlockpt(master) != 0 ||
      ::ptsname_r(master, name.data(), name.size()) != 0) {
    const int err = errno;
    ::close(master);
    errno = err;
    throw_errno("grantpt/unlockpt/ptsname");
  }
  const int flags = ::fcntl(master, F_GETFL);
  (void)::fcntl(master, F_SETFL, flags | O_NONBLOCK);
  const int keeper = ::open(name.data(), O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (keeper < 0) {
    const int err = errno;
    ::close(master);
    errno = err;
    throw_errno(std::string("open ") + name.data());
  }
  // Raw from the start: no echo of what we write, no line editing of what the driver sends.
  termios tio{};
  if (::tcgetattr(keeper, &tio) == 0) {
    ::cfmakeraw(&tio);
    (void)::tcsetattr(keeper, TCSANOW, &tio);
  }
  // Point the stable path at the new slave atomically.
  const std::filesystem::path tmp = link_.string() + ".new";
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  std::filesystem::create_symlink(name.data(), tmp, ec);
  if (!ec) std::filesystem::rename(tmp, link_, ec);
  if (ec) {
    ::close(keeper);
    ::close(master);
    throw std::system_error(ec, "ScipEmulator: symlink " + link_.string());
  }
  master_fd_ = master;
  keeper_fd_ = keeper;
  input_.clear();
  output_.clear();
  laser_on_ = false;
  stream_.reset();
}

void ScipEmulator::close_pty() {
  std::error_code ec;
  std::filesystem::remove(link_, ec);  // first, so nobody reopens the dying slave
  if (keeper_fd_ >= 0) ::close(keeper_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
  keeper_fd_ = -1;
  master_fd_ = -1;
  input_.clear();
  output_.clear();
  laser_on_ = false;
  stream_.reset();
}

void ScipEmulator::wake() {
  const char c = 'w';
  (void)!::write(wake_write_, &c, 1);
}

void ScipEmulator::emit_scans(uint64_t n) {
  {
    std::lock_guard lock(mutex_);
    credits_ += n;
  }
  wake();
}

void ScipEmulator::corrupt_next_data_lines(int n) {
  std::lock_guard lock(mutex_);
  corrupt_lines_ += n;
}

void ScipEmulator::truncate_next_frame() {
  std::lock_guard lock(mutex_);
  truncate_next_ = true;
}

void ScipEmulator::inject_garbage(std::string bytes) {
  {
    std::lock_guard lock(mutex_);
    if (master_fd_ >= 0) output_ += bytes;
  }
  wake();
}

void ScipEmulator::unplug() {
  std::unique_lock lock(mutex_);
  unplug_requested_ = true;
  lock.unlock();
  wake();
  lock.lock();
  changed_.wait(lock, [this] { return !unplug_requested_; });
}

void ScipEmulator::replug() {
  std::unique_lock lock(mutex_);
  replug_requested_ = true;
  lock.unlock();
  wake();
  lock.lock();
  changed_.wait(lock, [this] { return !replug_requested_; });
  if (!open_error_.empty()) throw std::runtime_error(open_error_);
}

ScipEmulator::Snapshot ScipEmulator::snapshot_locked() const {
  Snapshot s;
  s.plugged = master_fd_ >= 0;
  s.laser_on = laser_on_;
  s.streaming = stream_.has_value();
  s.scans_sent = scans_sent_;
  s.streams_started = streams_started_;
  s.credits = credits_;
  s.pending_bytes = output_.size();
  s.device_time_ms = device_time_ms_;
  s.commands = commands_;
  return s;
}

ScipEmulator::Snapshot ScipEmulator::snapshot() const {
  std::lock_guard lock(mutex_);
  return snapshot_locked();
}

bool ScipEmulator::wait_until(const std::function<bool(const Snapshot&)>& pred,
                              std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return pred(snapshot_locked()); });
}

void ScipEmulator::run() {
  std::array<char, 4096> buffer{};
  for (;;) {
    int master = -1;
    bool want_out = false;
    int timeout_ms = -1;
    {
      std::lock_guard lock(mutex_);
      if (stop_) return;
      if (unplug_requested_) {
        close_pty();
        unplug_requested_ = false;
      }
      if (replug_requested_) {
        open_error_.clear();
        try {
          close_pty();
          open_pty();
        } catch (const std::exception& e) {
          open_error_ = e.what();
        }
        replug_requested_ = false;
      }
      produce_scans();
      flush_output();
      master = master_fd_;
      want_out = !output_.empty();
      if (options_.scan_period.count() > 0 && stream_ && laser_on_) {
        const auto left = std::chrono::ceil<std::chrono::milliseconds>(
            next_free_scan_ - std::chrono::steady_clock::now());
        timeout_ms = static_cast<int>(std::clamp<int64_t>(left.count(), 0, 60'000));
      }
      changed_.notify_all();
    }

    std::array<pollfd, 2> fds{};
    fds[0] = {wake_read_, POLLIN, 0};
    nfds_t n = 1;
    if (master >= 0) {
      fds[1] = {master, static_cast<short>(POLLIN | (want_out ? POLLOUT : 0)), 0};
      n = 2;
    }
    const int r = ::poll(fds.data(), n, timeout_ms);
    if (r < 0 && errno != EINTR) return;
    if ((fds[0].revents & POLLIN) != 0) {
      while (::read(wake_read_, buffer.data(), buffer.size()) > 0) {
      }
    }
    if (n < 2 || (fds[1].revents & POLLIN) == 0) continue;

    std::lock_guard lock(mutex_);
    if (master_fd_ != master) continue;  // unplugged meanwhile (cannot happen: same thread)
    const ssize_t got = ::read(master, buffer.data(), buffer.size());
    if (got <= 0) continue;
    if (options_.silent) continue;
    input_.feed(std::string_view(buffer.data(), static_cast<std::size_t>(got)));
    // Commands may end with CR instead of LF.
    while (auto line = input_.next_line()) {
      std::string cmd = *line;
      std::size_t begin = 0;
      for (std::size_t i = 0; i <= cmd.size(); ++i) {
        if (i == cmd.size() || cmd[i] == '\r') {
          if (i > begin) handle_command(cmd.substr(begin, i - begin));
          begin = i + 1;
        }
      }
    }
  }
}

void ScipEmulator::reply(const std::string& echo, const std::string& status,
                         const std::vector<std::string>& body) {
  const char* eol = options_.crlf ? "\r\n" : "\n";
  output_ += echo + eol;
  output_ += scip::with_checksum(status) + eol;
  for (const auto& line : body) output_ += line + eol;
  output_ += eol;
}

void ScipEmulator::handle_command(const std::string& line) {
  commands_.push_back(line);
  const std::string name = line.rfind("SCIP2.0", 0) == 0 ? "SCIP2.0" : line.substr(0, 2);
  if (std::find(options_.refuse.begin(), options_.refuse.end(), name) != options_.refuse.end()) {
    reply(line, "0E");
    return;
  }
  const UrgModel& m = options_.model;
  if (name == "SCIP2.0") {
    reply(line, "0E");
  } else if (name == "VV") {
    reply(line, "00",
          {field("VEND", m.vendor), field("PROD", m.product), field("FIRM", m.firmware),
           field("PROT", m.protocol), field("SERI", m.serial)});
  } else if (name == "PP") {
    reply(line, "00",
          {field("MODL", m.model), field("DMIN", std::to_string(m.dmin)),
           field("DMAX", std::to_string(m.dmax)), field("ARES", std::to_string(m.ares)),
           field("AMIN", std::to_string(m.amin)), field("AMAX", std::to_string(m.amax)),
           field("AFRT", std::to_string(m.afrt)), field("SCAN", std::to_string(m.scan_rpm))});
  } else if (name == "II") {
    reply(line, "00",
          {field("MODL", m.model), field("LASR", laser_on_ ? "ON" : "OFF"),
           field("SCSP", "Initial(" + std::to_string(m.scan_rpm) + "[rpm])"),
           field("MESM", "Measuring by Normal Mode"), field("SBPS", "USB only"),
           field("TIME", encode_time(device_time_ms_)), field("STAT", "Sensor works well.")});
  } else if (name == "BM") {
    reply(line, laser_on_ ? "02" : "00");
    laser_on_ = true;
  } else if (name == "QT" || name == "RS") {
    stream_.reset();
    laser_on_ = false;
    reply(line, "00");
  } else if (name == "MD" || name == "MS") {
    auto echo = scip::parse_scan_echo(line);
    if (!echo) {
      reply(line, "01");
      return;
    }
    const scip::ScanRequest& r = echo->request;
    if (r.start_step > m.amax || r.end_step > m.amax) {
      reply(line, "04");
      return;
    }
    if (r.end_step < r.start_step) {
      reply(line, "05");
      return;
    }
    reply(line, "00");
    Stream s;
    s.echo = line;
    s.request = r;
    s.unlimited = r.scans == 0;
    s.remaining = r.scans;
    stream_ = s;
    laser_on_ = true;
    ++streams_started_;
    next_free_scan_ = std::chrono::steady_clock::now() + options_.scan_period;
  } else if (name == "GD" || name == "GS") {
    auto echo = scip::parse_scan_echo(line);
    if (!echo) {
      reply(line, "01");
      return;
    }
    const scip::ScanRequest& r = echo->request;
    if (r.start_step > m.amax || r.end_step > m.amax) {
      reply(line, "04");
      return;
    }
    if (r.end_step < r.start_step) {
      reply(line, "05");
      return;
    }
    if (!laser_on_) {
      reply(line, "10");
      return;
    }
    const auto values = measure(r);
    reply(line, "00", scip::build_scan_body(device_time_ms_ & 0xFFFFFFU, values, r.encoding));
    device_time_ms_ += static_cast<uint32_t>(60000 / m.scan_rpm);
  } else {
    reply(line, "0E");
  }
}

std::vector<uint32_t> ScipEmulator::measure(const scip::ScanRequest& r) {
  const int steps = r.end_step - r.start_step + 1;
  std::vector<uint16_t> raw = ranges_ ? ranges_(r.start_step, r.end_step) : std::vector<uint16_t>{};
  raw.resize(static_cast<std::size_t>(steps), 0);
  const auto cluster = static_cast<std::size_t>(r.cluster <= 0 ? 1 : r.cluster);
  std::vector<uint32_t> values;
  values.reserve(scip::value_count(r));
  for (std::size_t i = 0; i < raw.size(); i += cluster) {
    const std::size_t end = std::min(raw.size(), i + cluster);
    uint32_t best = raw[i];
    bool have_valid = false;
    for (std::size_t j = i; j < end; ++j) {
      if (raw[j] < 20) continue;
      if (!have_valid || raw[j] < best) best = raw[j];
      have_valid = true;
    }
    if (r.encoding == scip::Encoding::kTwoChar) best = std::min<uint32_t>(best, 4095);
    values.push_back(best);
  }
  return values;
}

void ScipEmulator::produce_scans() {
  if (master_fd_ < 0 || !stream_ || !laser_on_ || options_.silent) return;
  if (options_.scan_period.count() > 0) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_free_scan_) {
      ++credits_;
      next_free_scan_ = now + options_.scan_period;
    }
  }
  const char* eol = options_.crlf ? "\r\n" : "\n";
  while (credits_ > 0 && stream_) {
    --credits_;
    Stream& s = *stream_;
    std::string echo = s.echo;
    if (!s.unlimited) {
      --s.remaining;
      const std::string count = std::to_string(s.remaining);
      echo.replace(13, 2, std::string(2 - count.size(), '0') + count);
    }
    std::vector<std::string> body =
        scip::build_scan_body(device_time_ms_ & 0xFFFFFFU, measure(s.request), s.request.encoding);
    device_time_ms_ += static_cast<uint32_t>(60000 / options_.model.scan_rpm);
    for (std::size_t i = 1; i < body.size() && corrupt_lines_ > 0; ++i, --corrupt_lines_) {
      char& sum = body[i].back();
      sum = static_cast<char>(((sum - 0x30 + 1) & 0x3F) + 0x30);
    }
    std::string frame = echo + eol + scip::with_checksum("99") + eol;
    for (const auto& line : body) frame += line + eol;
    frame += eol;
    if (truncate_next_) {
      truncate_next_ = false;
      frame.resize(frame.size() / 2);
    }
    output_ += frame;
    ++scans_sent_;
    if (!s.unlimited && s.remaining <= 0) stream_.reset();
  }
}

void ScipEmulator::flush_output() {
  if (master_fd_ < 0) {
    output_.clear();
    return;
  }
  while (!output_.empty()) {
    const ssize_t n = ::write(master_fd_, output_.data(), output_.size());
    if (n <= 0) return;  // EAGAIN: the pty is full; poll for POLLOUT
    output_.erase(0, static_cast<std::size_t>(n));
  }
}

}  // namespace sensornet::lidar::testing

#include "sensornet/lidar/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace sensornet::lidar {
namespace {

speed_t to_speed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    default: return B0;
  }
}

std::string describe(const std::string& path, const char* what, int err) {
  return path + ": " + what + ": " + std::strerror(err);
}

int poll_ms(std::chrono::milliseconds timeout) {
  if (timeout.count() <= 0) return 0;
  if (timeout.count() > 1'000'000) return 1'000'000;
  return static_cast<int>(timeout.count());
}

}  // namespace

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

bool SerialPort::supported_baud(int baud) noexcept { return to_speed(baud) != B0; }

void SerialPort::open(const std::string& path, int baud) {
  close();
  const speed_t speed = to_speed(baud);
  if (speed == B0) {
    throw std::invalid_argument(path + ": unsupported baud rate " + std::to_string(baud));
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw SerialError(describe(path, "cannot open", err), err);
  }
  auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    throw SerialError(describe(path, what, err), err);
  };
  if (::isatty(fd) == 0) fail("not a terminal");
  // Keep a second process from reading the same device (ignored where unsupported).
  (void)::ioctl(fd, TIOCEXCL);
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) fail("tcgetattr");
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // Reads are driven by poll(); a read returns whatever is there.
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0) fail("cfsetspeed");
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) fail("tcsetattr");
  (void)::tcflush(fd, TCIFLUSH);
  fd_ = fd;
  path_ = path;
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) {
    // Drop exclusivity first: another holder of the tty (an emulator) keeps it alive.
    (void)::ioctl(fd_, TIOCNXCL);
    ::close(fd_);
    fd_ = -1;
  }
}

void SerialPort::write_all(std::string_view data, std::chrono::milliseconds timeout) {
  if (fd_ < 0) throw SerialError(path_ + ": write on a closed port", EBADF);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!data.empty()) {
    const ssize_t n = ::write(fd_, data.data(), data.size());
    if (n > 0) {
      data.remove_prefix(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      const int err = errno;
      throw SerialError(describe(path_, "write failed", err), err);
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) throw SerialError(path_ + ": write timed out", ETIMEDOUT);
    pollfd p{fd_, POLLOUT, 0};
    const int r = ::poll(&p, 1, poll_ms(left));
    if (r < 0 && errno != EINTR) {
      const int err = errno;
      throw SerialError(describe(path_, "poll failed", err), err);
    }
    if (r > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
      throw SerialError(path_ + ": device hung up", 0);
    }
  }
}

std::size_t SerialPort::read_some(char* buffer, std::size_t size,
                                  std::chrono::milliseconds timeout) {
  if (fd_ < 0) throw SerialError(path_ + ": read on a closed port", EBADF);
  pollfd p{fd_, POLLIN, 0};
  int r = 0;
  do {
    r = ::poll(&p, 1, poll_ms(timeout));
  } while (r < 0 && errno == EINTR);
  if (r < 0) {
    const int err = errno;
    throw SerialError(describe(path_, "poll failed", err), err);
  }
  if (r == 0) return 0;
  if ((p.revents & POLLIN) == 0) {
    if ((p.revents & POLLNVAL) != 0) throw SerialError(path_ + ": descriptor invalid", EBADF);
    throw SerialError(path_ + ": device hung up", 0);
  }
  const ssize_t n = ::read(fd_, buffer, size);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n == 0) throw SerialError(path_ + ": end of file (device gone)", 0);
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
  const int err = errno;
  throw SerialError(describe(path_, "read failed", err), err);
}

void SerialPort::flush_input() noexcept {
  if (fd_ >= 0) (void)::tcflush(fd_, TCIFLUSH);
}

bool SerialPort::path_still_names_device() const noexcept {
  if (fd_ < 0) return false;
  struct stat by_path {};
  struct stat by_fd {};
  if (::stat(path_.c_str(), &by_path) != 0 || ::fstat(fd_, &by_fd) != 0) return false;
  return by_path.st_rdev == by_fd.st_rdev && by_path.st_ino == by_fd.st_ino &&
         by_path.st_dev == by_fd.st_dev;
}

}  // namespace sensornet::lidar

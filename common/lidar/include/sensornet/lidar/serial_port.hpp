#pragma once
// A raw termios serial port (8N1, no flow control, no echo) with poll()-based timeouts.
// Also works on a pseudo-terminal slave (the SCIP emulator in tests).

#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sensornet::lidar {

// An I/O failure on an open port: error, EOF or hang-up (the device went away).
class SerialError : public std::runtime_error {
 public:
  SerialError(const std::string& what, int error_number)
      : std::runtime_error(what), errno_(error_number) {}
  int error_number() const noexcept { return errno_; }  // 0 for EOF / hang-up

 private:
  int errno_;
};

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort() { close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;

  // Opens `path` non-blocking, exclusive (TIOCEXCL), raw mode at `baud`, flushes input.
  // Throws SerialError naming the path; std::invalid_argument for an unsupported baud.
  void open(const std::string& path, int baud);
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }
  const std::string& path() const noexcept { return path_; }

  // Writes every byte, waiting up to `timeout` overall. Throws SerialError.
  void write_all(std::string_view data, std::chrono::milliseconds timeout);
  // Waits up to `timeout` for input and reads what is available (at most `size`).
  // Returns 0 on timeout. Throws SerialError on error, EOF or hang-up.
  std::size_t read_some(char* buffer, std::size_t size, std::chrono::milliseconds timeout);
  // Drops unread input.
  void flush_input() noexcept;
  // False when the path no longer exists or names another device than the open one.
  bool path_still_names_device() const noexcept;

  // Speeds termios knows (9600 .. 921600); false otherwise.
  static bool supported_baud(int baud) noexcept;

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace sensornet::lidar

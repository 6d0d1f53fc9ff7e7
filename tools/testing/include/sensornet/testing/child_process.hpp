#pragma once
// A child process with its stdin and stdout on pipes, killed if still running when
// the object goes.

#include <sys/types.h>

#include <string>
#include <string_view>
#include <vector>

namespace sensornet::testing {

struct ChildOptions {
  bool stderr_to_stdout = false;  // the child's stderr into the same pipe as its stdout
  // > 0: the stdout pipe holds about this many bytes (F_SETPIPE_SZ; at least a page). A
  // child that writes more blocks until the parent reads: a test can hold a child at a
  // point of its output without any timing.
  int pipe_bytes = 0;
};

class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv, const ChildOptions& options = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  int stdin_fd() const { return stdin_fd_; }    // write end of the child's stdin
  int stdout_fd() const { return stdout_fd_; }  // read end of the child's stdout
  // Reads one line of the child's stdout (without the newline); "" at end of file.
  std::string read_line();
  // Reads the child's stdout until it closes.
  std::string read_all();
  // Reads the child's stdout until what was read contains `text` (true), or it closes
  // (false). `read` gets what was read.
  bool read_until(std::string_view text, std::string& read);
  // Waits for the child to end; its exit code, or 128 + signal.
  int wait();
  // Sends SIGTERM (a clean stop request) to the child.
  void terminate();
  // Sends `sig` to the child.
  void send_signal(int sig);

 private:
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int stdout_fd_ = -1;
};

}  // namespace sensornet::testing

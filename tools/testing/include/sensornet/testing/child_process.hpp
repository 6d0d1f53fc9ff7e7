#pragma once
// A child process with its stdin and stdout on pipes, killed if still running when
// the object goes.

#include <sys/types.h>

#include <string>
#include <vector>

namespace sensornet::testing {

class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  int stdin_fd() const { return stdin_fd_; }    // write end of the child's stdin
  int stdout_fd() const { return stdout_fd_; }  // read end of the child's stdout
  // Reads one line of the child's stdout (without the newline); "" at end of file.
  std::string read_line();
  // Reads the child's stdout until it closes.
  std::string read_all();
  // Waits for the child to end; its exit code, or 128 + signal.
  int wait();
  // Sends SIGTERM (a clean stop request) to the child.
  void terminate();

 private:
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int stdout_fd_ = -1;
};

}  // namespace sensornet::testing

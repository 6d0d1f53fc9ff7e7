#include "sensornet/testing/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <string_view>

extern char** environ;

namespace sensornet::testing {

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const ChildOptions& options) {
  int in[2];
  int out[2];
  if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0) {
    throw std::runtime_error("ChildProcess: pipe failed");
  }
  if (options.pipe_bytes > 0 && ::fcntl(out[0], F_SETPIPE_SZ, options.pipe_bytes) < 0) {
    throw std::runtime_error("ChildProcess: cannot set the pipe's size");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  if (options.stderr_to_stdout) posix_spawn_file_actions_adddup2(&actions, out[1], STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(in[0]);
  ::close(out[1]);
  stdin_fd_ = in[1];
  stdout_fd_ = out[0];
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("ChildProcess: cannot start " + argv.at(0));
  }
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
  if (stdout_fd_ >= 0) ::close(stdout_fd_);
}

std::string ChildProcess::read_line() {
  std::string line;
  char c = 0;
  while (::read(stdout_fd_, &c, 1) == 1) {
    if (c == '\n') return line;
    line.push_back(c);
  }
  return line;
}

std::string ChildProcess::read_all() {
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::read(stdout_fd_, buf, sizeof buf)) > 0;) {
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

bool ChildProcess::read_until(std::string_view text, std::string& read) {
  if (read.find(text) != std::string::npos) return true;
  char c = 0;
  while (::read(stdout_fd_, &c, 1) == 1) {
    read.push_back(c);
    if (std::string_view(read).ends_with(text)) return true;
  }
  return false;
}

void ChildProcess::terminate() { send_signal(SIGTERM); }

void ChildProcess::send_signal(int sig) {
  if (pid_ > 0) ::kill(pid_, sig);
}

int ChildProcess::wait() {
  int status = 0;
  if (pid_ <= 0 || ::waitpid(pid_, &status, 0) != pid_) return -1;
  pid_ = -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

}  // namespace sensornet::testing

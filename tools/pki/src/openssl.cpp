#include "sensornet/pki/openssl.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace sensornet::pki {
namespace {

struct Pipe {
  int fd[2] = {-1, -1};
  Pipe() {
    if (::pipe2(fd, O_CLOEXEC) != 0)
      throw OpensslError(std::string("pipe: ") + std::strerror(errno));
  }
  ~Pipe() { close_both(); }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
  void close_end(int i) {
    if (fd[i] >= 0) ::close(fd[i]);
    fd[i] = -1;
  }
  void close_both() {
    close_end(0);
    close_end(1);
  }
};

std::string command_line(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) out += (out.empty() ? "" : " ") + a;
  return out;
}

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options) {
  if (argv.empty()) throw OpensslError("run_process: no program");
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string cwd = options.cwd.string();

  Pipe out, err, exec_errno;
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (null_fd < 0) throw OpensslError(std::string("/dev/null: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(null_fd);
    throw OpensslError(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // The child: only async-signal-safe calls until exec.
    ::dup2(null_fd, 0);
    ::dup2(out.fd[1], 1);
    ::dup2(err.fd[1], 2);
    ::umask(options.umask);
    int failed = 0;
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) failed = errno;
    if (failed == 0) {
      ::execvp(args[0], args.data());
      failed = errno;
    }
    [[maybe_unused]] const auto n = ::write(exec_errno.fd[1], &failed, sizeof failed);
    ::_exit(127);
  }
  ::close(null_fd);
  out.close_end(1);
  err.close_end(1);
  exec_errno.close_end(1);

  ProcessResult result;
  pollfd fds[2] = {{out.fd[0], POLLIN, 0}, {err.fd[0], POLLIN, 0}};
  std::string* sinks[2] = {&result.out, &result.err};
  int open_fds = 2;
  char buffer[4096];
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[i]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        fds[i].fd = -1;  // closed (the Pipe closes it)
        --open_fds;
      }
    }
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);

  int exec_error = 0;
  if (::read(exec_errno.fd[0], &exec_error, sizeof exec_error) ==
      static_cast<ssize_t>(sizeof exec_error)) {
    throw OpensslError("cannot run '" + argv[0] + "'" + (cwd.empty() ? "" : " in " + cwd) + ": " +
                       std::strerror(exec_error));
  }
  return result;
}

ProcessResult Openssl::try_run(const std::vector<std::string>& args,
                               const ProcessOptions& options) const {
  std::vector<std::string> argv{program_};
  argv.insert(argv.end(), args.begin(), args.end());
  spdlog::debug("running: {}", command_line(argv));
  return run_process(argv, options);
}

std::string Openssl::run(const std::vector<std::string>& args, const std::string& what,
                         const ProcessOptions& options) const {
  auto result = try_run(args, options);
  if (result.status != 0) {
    std::vector<std::string> argv{program_};
    argv.insert(argv.end(), args.begin(), args.end());
    std::string err = result.err;
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw OpensslError(what + ": `" + command_line(argv) + "` exited with " +
                       std::to_string(result.status) + (err.empty() ? "" : ":\n" + err));
  }
  return std::move(result.out);
}

}  // namespace sensornet::pki

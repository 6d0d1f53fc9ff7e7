#pragma once
// The `openssl` command-line tool (OpenSSL 3.0, Debian package openssl) as a child process:
// an argv vector, never a shell; its exit status checked and its stderr in the error.

#include <sys/types.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace sensornet::pki {

class OpensslError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ProcessResult {
  int status = -1;  // the exit code, or 128 + signal
  std::string out;  // stdout
  std::string err;  // stderr
};

struct ProcessOptions {
  std::filesystem::path cwd;  // empty: this process's
  mode_t umask = 022;         // the child's umask (077 for anything writing a private key)
  std::string input;          // written to the child's stdin
};

// Runs argv[0] (looked up in PATH when it has no '/') with stdout and stderr captured.
// Throws OpensslError only when the process cannot be started.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options = {});

class Openssl {
 public:
  explicit Openssl(std::string program = "openssl") : program_(std::move(program)) {}

  // Runs `openssl args...`; throws OpensslError with `what`, the command and its stderr
  // when it does not exit 0. Returns its stdout.
  std::string run(const std::vector<std::string>& args, const std::string& what,
                  const ProcessOptions& options = {}) const;
  // Runs it and returns the result whatever the status (checks that may fail).
  ProcessResult try_run(const std::vector<std::string>& args,
                        const ProcessOptions& options = {}) const;

  const std::string& program() const { return program_; }

 private:
  std::string program_;
};

}  // namespace sensornet::pki

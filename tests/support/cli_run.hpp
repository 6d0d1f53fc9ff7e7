#pragma once
// Runs a command-line tool as the tests' shell would: its exit code, stdout and stderr
// together.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace sensornet::testing {

struct CliRun {
  int status = -1;     // the exit code; -1 when killed
  std::string output;  // stdout and stderr
};

// Runs `command` through the shell (stderr joined to stdout).
inline CliRun run_command(const std::string& command) {
  CliRun run;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace sensornet::testing

#pragma once
// A run stopped by a signal at a point of its own output, without timing: the child's
// stderr and stdout go into one pipe that holds a page; the parent reads up to `text` (a
// progress line), stops reading and sends the signal. A run that writes a progress line
// every few steps can get only a page of them further before it waits on the pipe, so a
// run whose progress lines add up to more than a page is still running when the signal
// comes. Then the parent reads the rest and waits for the exit code.

#include <string>
#include <string_view>
#include <vector>

#include "sensornet/testing/child_process.hpp"

namespace sensornet::testing {

struct InterruptedRun {
  bool reached = false;  // `text` came before the child ended
  int exit_code = -1;    // 128 + signal when killed
  std::string output;    // stderr and stdout
};

inline InterruptedRun interrupt_at(const std::vector<std::string>& argv, std::string_view text,
                                   int sig) {
  ChildProcess child(argv, {.stderr_to_stdout = true, .pipe_bytes = 4096});
  InterruptedRun r;
  r.reached = child.read_until(text, r.output);
  if (r.reached) child.send_signal(sig);
  r.output += child.read_all();
  r.exit_code = child.wait();
  return r;
}

}  // namespace sensornet::testing

#pragma once
// SIGINT/SIGTERM handling for nodes. Construct it first thing in main(), before any
// thread starts: it blocks the two signals in every thread and waits for them on a
// thread of its own, so that the callbacks it runs may lock, notify and log (a
// signal handler could do none of that safely).

#include <atomic>
#include <functional>
#include <thread>
#include <vector>

namespace sensornet::app {

class Shutdown {
 public:
  Shutdown();
  ~Shutdown();
  Shutdown(const Shutdown&) = delete;
  Shutdown& operator=(const Shutdown&) = delete;

  bool requested() const { return requested_.load(); }
  // The signal that asked (SIGINT, SIGTERM), 0 before one did or after request().
  int signal() const { return signal_.load(); }
  // The exit code of a run cut short by it: 128 + the signal (130 for SIGINT, 143 for
  // SIGTERM), what a shell reports for a process the signal killed, so scripts see the
  // same either way; 1 after request().
  int exit_code() const;
  // "SIGINT", "SIGTERM", or "a request" (for log lines).
  const char* signal_name() const;
  // Runs on the signal thread when a signal arrives (or on request()).
  void on_request(std::function<void()> callback);
  // Asks for shutdown from inside the program, as a signal would.
  void request();

 private:
  void notify(int sig);

  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
  std::vector<std::function<void()>> callbacks_;
  std::thread thread_;
};

}  // namespace sensornet::app

#include "sensornet/app/teardown_watchdog.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

namespace sensornet::app {

void exit_if_teardown_hangs(const char* who, std::chrono::milliseconds limit, int code) {
  // The message is made now: when it is needed the process may be half torn down (the
  // logger among what is gone), so the thread only write()s and _Exit()s.
  const std::string message =
      std::string(who) + ": DDS teardown did not finish within " + std::to_string(limit.count()) +
      " ms after the work was done (a vendor deadlock); exiting without it\n";
  std::thread([message, limit, code] {
    std::this_thread::sleep_for(limit);
    std::fflush(nullptr);
    const ssize_t n = ::write(STDERR_FILENO, message.data(), message.size());
    static_cast<void>(n);
    std::_Exit(code);
  }).detach();
}

}  // namespace sensornet::app

// The teardown bound: a process whose teardown hangs (here: blocks forever) ends with the
// given code and says why on stderr; one that ends first is not held up by it.

#include "sensornet/app/teardown_watchdog.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

namespace sensornet::app {
namespace {

struct Child {
  int status = 0;
  std::string err;
};

// Runs `body` in a forked child with its stderr captured.
template <typename F>
Child run_child(F body) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    body();
    _exit(99);
  }
  close(fds[1]);
  Child c;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;)
    c.err.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  waitpid(pid, &c.status, 0);
  return c;
}

TEST(TeardownWatchdog, AHungTeardownEndsWithTheCodeAndSaysWhy) {
  const Child c = run_child([] {
    exit_if_teardown_hangs("test_node", std::chrono::milliseconds(50), 7);
    for (;;) pause();  // a teardown that never returns
  });
  ASSERT_TRUE(WIFEXITED(c.status)) << c.status;
  EXPECT_EQ(WEXITSTATUS(c.status), 7);
  EXPECT_NE(c.err.find("test_node: DDS teardown did not finish within 50 ms"), std::string::npos)
      << c.err;
}

TEST(TeardownWatchdog, ATeardownThatEndsIsNotHeldUp) {
  const Child c = run_child([] {
    exit_if_teardown_hangs("test_node", std::chrono::hours(1), 7);
    _exit(0);
  });
  ASSERT_TRUE(WIFEXITED(c.status));
  EXPECT_EQ(WEXITSTATUS(c.status), 0);
  EXPECT_EQ(c.err, "");
}

}  // namespace
}  // namespace sensornet::app

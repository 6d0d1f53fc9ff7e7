// LD_PRELOAD shim for the offline tests: a process that opens an IP socket (every DDS
// participant does, for discovery) is aborted on the spot, naming the call. Offline runs
// must get through with it; the live node must not.

#include <dlfcn.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

extern "C" int socket(int domain, int type, int protocol) {
  if (domain == AF_INET || domain == AF_INET6) {
    const char msg[] = "no_network: an IP socket was opened (a DDS participant?)\n";
    (void)!write(STDERR_FILENO, msg, sizeof msg - 1);
    std::abort();
  }
  using Socket = int (*)(int, int, int);
  static const auto next = reinterpret_cast<Socket>(dlsym(RTLD_NEXT, "socket"));
  return next(domain, type, protocol);
}

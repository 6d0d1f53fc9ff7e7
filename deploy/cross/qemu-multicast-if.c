/* For running an aarch64 Fast DDS program under qemu-user only; never deployed.
 *
 * qemu-user 7.2 (Debian 12) does not translate setsockopt(IPPROTO_IP, IP_MULTICAST_IF):
 * it answers ENOPROTOOPT (QEMU issue 1837). Fast DDS sets that option on each of its UDP
 * output sockets and, when it fails, opens none, so a Fast DDS participant under qemu
 * discovers nobody and sends nothing. Preloaded (qemu-aarch64 -E LD_PRELOAD=...), this
 * reports success for that one option, which on loopback changes nothing (the outbound
 * interface of multicast, which loopback runs do not use); every other call is passed on.
 * deploy/cross/build-aarch64.sh builds it with the cross compiler. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <netinet/in.h>
#include <sys/socket.h>

typedef int (*setsockopt_fn)(int, int, int, const void*, socklen_t);

int setsockopt(int fd, int level, int name, const void* value, socklen_t length) {
  static setsockopt_fn real = 0;
  if (level == IPPROTO_IP && name == IP_MULTICAST_IF) return 0;
  if (real == 0) real = (setsockopt_fn)dlsym(RTLD_NEXT, "setsockopt");
  return real(fd, level, name, value, length);
}

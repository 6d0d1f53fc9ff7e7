// LD_PRELOAD shim for the output tests: a full disk under one directory. With
// SENSORNET_FULL_DISK_DIR set (an absolute, canonical path), a regular file under it cannot
// grow past SENSORNET_FULL_DISK_BYTES bytes (default 0): write() stops short there and then
// fails with ENOSPC, as on a full device. Other files, and processes without the variable,
// are untouched. The variables are read at every call, so a test that links this file in
// (rather than preloading it) can arm and disarm it with setenv()/unsetenv().

#include <dlfcn.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace {

using Write = ssize_t (*)(int, const void*, size_t);

Write next_write() {
  static const auto next = reinterpret_cast<Write>(dlsym(RTLD_NEXT, "write"));
  return next;
}

// Bytes `fd` may still take: SSIZE_MAX when the shim is off or the file is elsewhere.
ssize_t room(int fd) {
  const char* dir = std::getenv("SENSORNET_FULL_DISK_DIR");
  if (dir == nullptr || *dir == '\0') return SSIZE_MAX;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return SSIZE_MAX;
  char link[64];
  char path[PATH_MAX];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = ::readlink(link, path, sizeof path - 1);
  if (n <= 0) return SSIZE_MAX;
  const std::string_view file(path, static_cast<std::size_t>(n));
  const std::string_view prefix(dir);
  if (!file.starts_with(prefix) ||
      (file.size() > prefix.size() && file[prefix.size()] != '/' && prefix.back() != '/')) {
    return SSIZE_MAX;
  }
  const char* bytes = std::getenv("SENSORNET_FULL_DISK_BYTES");
  const long long limit = bytes != nullptr ? std::atoll(bytes) : 0;
  const off_t at = ::lseek(fd, 0, SEEK_CUR);
  const long long used = at >= 0 ? static_cast<long long>(at) : static_cast<long long>(st.st_size);
  return limit > used ? static_cast<ssize_t>(limit - used) : 0;
}

}  // namespace

extern "C" ssize_t write(int fd, const void* buf, size_t count) {
  const ssize_t left = room(fd);
  if (left == 0 && count > 0) {
    errno = ENOSPC;
    return -1;
  }
  if (static_cast<size_t>(left) < count) count = static_cast<size_t>(left);
  return next_write()(fd, buf, count);
}

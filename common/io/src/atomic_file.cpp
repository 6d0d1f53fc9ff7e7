#include "sensornet/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <tuple>
#include <utility>

namespace sensornet::io {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kTag = ".tmp.";

std::string describe(const fs::path& file, const std::string& what, int error) {
  std::string s = file.string() + ": " + what;
  if (error != 0) s += std::string(": ") + std::strerror(error);
  return s;
}

fs::path directory_of(const fs::path& file) {
  return file.has_parent_path() ? file.parent_path() : fs::path(".");
}

// A new file beside `target`, open for writing. pid and a counter: unique among concurrent
// writers without mkstemp, whose 0600 would survive the rename (outputs keep the umask's
// permissions, as a plain open would give them).
std::pair<fs::path, int> create_temporary(const fs::path& target) {
  if (target.filename().empty()) throw FileError(target, "not a file name", 0);
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path candidate = target;
    // The target's extension last again: writers that add theirs to a name without it
    // (the MCAP writer) keep the name given.
    candidate += std::string(kTag) + std::to_string(::getpid()) + "." +
                 std::to_string(counter.fetch_add(1)) + target.extension().string();
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return {candidate, fd};
    if (errno != EEXIST) throw FileError(target, "cannot open for writing", errno);
  }
  throw FileError(target, "cannot open for writing", EEXIST);
}

// After the rename: without syncing the directory a crash can lose the new name.
void sync_directory_of(const fs::path& target) {
  const fs::path dir = directory_of(target);
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd < 0) throw FileError(target, "written, but cannot open its directory to sync", errno);
  // EINVAL: a file system that cannot sync directories (the rename is as durable as it gets).
  const int rc = ::fsync(dir_fd);
  const int error = errno;
  ::close(dir_fd);
  if (rc != 0 && error != EINVAL) {
    throw FileError(target, "written, but its directory cannot be synced", error);
  }
}

}  // namespace

FileError::FileError(const fs::path& file, const std::string& what, int error)
    : std::runtime_error(describe(file, what, error)), file_(file), error_(error) {}

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  std::error_code ec;
  const fs::file_status st = fs::status(target_, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    // A device or a pipe (/dev/stdout, /dev/null, a FIFO): nothing to replace, and a rename
    // would put a file in its place. Written straight to, every write still checked.
    fd_ = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd_ < 0) throw FileError(target_, "cannot open for writing", errno);
    return;
  }
  // Through a symbolic link: the file it names is replaced, the link stays.
  real_ = target_;
  if (fs::is_symlink(fs::symlink_status(target_, ec))) {
    std::error_code unresolved;
    fs::path resolved = fs::weakly_canonical(target_, unresolved);
    if (!unresolved) real_ = std::move(resolved);
  }
  std::tie(temporary_, fd_) = create_temporary(real_);
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
  temporary_.clear();
}

void AtomicFile::fail(const std::string& what, int error) {
  discard();
  throw FileError(target_, what, error);
}

void AtomicFile::write(std::string_view bytes) {
  if (fd_ < 0) throw FileError(target_, "write after commit or failure", 0);
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", errno);
    }
    // write() returning 0 for a non-empty buffer makes no progress: as good as a full disk.
    if (n == 0) fail("cannot write", ENOSPC);
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw FileError(target_, "commit after commit or failure", 0);
  if (temporary_.empty()) {  // a device or a pipe
    if (::close(std::exchange(fd_, -1)) != 0) throw FileError(target_, "cannot write", errno);
    return;
  }
  // Without the fsync a crash after the rename can leave the new name on an empty file.
  if (::fsync(fd_) != 0) fail("cannot write (fsync)", errno);
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) fail("cannot write (close)", errno);
  if (::rename(temporary_.c_str(), real_.c_str()) != 0) fail("cannot rename into place", errno);
  temporary_.clear();
  sync_directory_of(real_);
}

TemporaryPath::TemporaryPath(fs::path target) : target_(std::move(target)) {
  int fd = -1;
  std::tie(temporary_, fd) = create_temporary(target_);
  ::close(fd);  // the name is reserved; the writer opens it again itself
}

TemporaryPath::~TemporaryPath() {
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
}

void TemporaryPath::commit() {
  if (temporary_.empty()) throw FileError(target_, "commit after commit or failure", 0);
  const auto fail = [&](const std::string& what, int error) {
    ::unlink(temporary_.c_str());
    temporary_.clear();
    throw FileError(target_, what, error);
  };
  const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("cannot open what was written to sync it", errno);
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (rc != 0) fail("cannot write (fsync)", error);
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) fail("cannot rename into place", errno);
  temporary_.clear();
  sync_directory_of(target_);
}

void write_file(const fs::path& file, std::string_view bytes) {
  AtomicFile f(file);
  f.write(bytes);
  f.commit();
}

void write_file(const fs::path& file, const std::function<void(std::ostream&)>& fill) {
  std::ostringstream out;
  fill(out);
  write_file(file, out.view());
}

void sync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FileError(path, "cannot open to sync", errno);
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  // EINVAL: a file system that cannot sync directories (as durable as it gets there).
  if (rc != 0 && !(error == EINVAL && fs::is_directory(path))) {
    throw FileError(path, "cannot sync", error);
  }
}

void rename_durably(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) {
    throw FileError(to, "cannot rename " + from.string() + " to it", errno);
  }
  sync_directory_of(to);
}

bool is_temporary(std::string_view name) {
  const auto at = name.rfind(kTag);
  if (at == std::string_view::npos || at == 0) return false;
  const std::string_view target = name.substr(0, at);
  std::string_view rest = name.substr(at + kTag.size());  // "<pid>.<n><target's extension>"
  const std::string extension = fs::path(target).extension().string();
  if (rest.size() < extension.size() || !rest.ends_with(extension)) return false;
  rest.remove_suffix(extension.size());
  const auto dot = rest.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == rest.size()) return false;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (i != dot && (rest[i] < '0' || rest[i] > '9')) return false;
  }
  return true;
}

}  // namespace sensornet::io

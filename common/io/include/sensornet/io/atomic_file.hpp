#pragma once
// Output files that are either the old bytes or the new ones, never a mix or a stump: the
// bytes go to a temporary beside the target, every write, flush and close is checked, the
// temporary is fsynced and renamed over the target, and the directory is fsynced so the
// rename survives a crash. On any error the temporary is removed and io::FileError names
// the target and the system's reason ("trajectory.txt: cannot write: No space left on
// device"); the target is left as it was.
//
//   io::write_file(dir / "stats.json", j.dump(2) + "\n");
//   io::write_file(dir / "trajectory.txt", [&](std::ostream& out) { out << ...; });
//
// A process killed mid-write leaves the target untouched and at most a temporary behind,
// named "<target>.tmp.<pid>.<n><target's extension>" (is_temporary() tells such names
// apart). A target that is a symbolic link has the file it names replaced; one that is a
// device or a pipe (/dev/stdout, /dev/null) is written straight to (nothing to replace).

#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sensornet::io {

class FileError : public std::runtime_error {
 public:
  // "<file>: <what>: <strerror(error)>", or "<file>: <what>" when error is 0.
  FileError(const std::filesystem::path& file, const std::string& what, int error);
  const std::filesystem::path& file() const { return file_; }
  int error() const { return error_; }  // errno, 0 when none

 private:
  std::filesystem::path file_;
  int error_;
};

// One target being written. Nothing is visible at the target until commit(); destroying
// an uncommitted AtomicFile (an exception on the way) removes the temporary.
class AtomicFile {
 public:
  // Creates the temporary in the target's directory (which must exist). Throws FileError.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // All of `bytes`, or FileError (the temporary is then removed).
  void write(std::string_view bytes);
  // fsync, close, rename over the target, fsync the directory. Throws FileError.
  void commit();

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return temporary_; }

 private:
  [[noreturn]] void fail(const std::string& what, int error);
  void discard() noexcept;

  std::filesystem::path target_;
  std::filesystem::path real_;       // the target, through a symbolic link
  std::filesystem::path temporary_;  // empty for a device or a pipe (written straight to)
  int fd_ = -1;
};

// For writers that open their file by name and stream into it for long (the MCAP writer):
// a temporary name beside `target` to give them, renamed over the target by commit() once
// they have closed it (fsynced first, the directory after), removed if never committed.
// A run that dies leaves the old target and the temporary as the writer left it.
class TemporaryPath {
 public:
  explicit TemporaryPath(std::filesystem::path target);  // throws FileError
  ~TemporaryPath();
  TemporaryPath(const TemporaryPath&) = delete;
  TemporaryPath& operator=(const TemporaryPath&) = delete;

  const std::filesystem::path& path() const { return temporary_; }
  const std::filesystem::path& target() const { return target_; }
  void commit();  // throws FileError (the temporary is then removed)

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
};

// Writes `bytes` to `file` as above.
void write_file(const std::filesystem::path& file, std::string_view bytes);
// Writes what `fill` puts into the stream (built in memory first: a throw from `fill`
// leaves the target as it was).
void write_file(const std::filesystem::path& file, const std::function<void(std::ostream&)>& fill);

// For a set of files that must appear together (a directory built aside, then renamed into
// place whole): fsync a file or a directory by name. Throws FileError.
void sync_path(const std::filesystem::path& path);
// rename(from, to), then fsync to's directory so the new name survives a crash. Throws
// FileError naming `to`.
void rename_durably(const std::filesystem::path& from, const std::filesystem::path& to);

// Whether `name` (a file name, no directory) is one of AtomicFile's temporaries.
bool is_temporary(std::string_view name);

}  // namespace sensornet::io

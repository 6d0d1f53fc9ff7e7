// The atomic file writer: a target holds its old bytes or its new ones, never a mix, a stump
// or nothing; whatever fails (a throw on the way, a missing directory, a full disk) leaves
// no temporary behind and names the file with the reason. The full disk is
// tests/support/full_disk.cpp, linked into this binary and armed with setenv().

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "sensornet/io/atomic_file.hpp"

namespace sensornet::io {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("sensornet_io_test_" + std::to_string(::getpid())) /
           info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    dir_ = fs::canonical(dir_);  // as /proc/self/fd shows it, for the full-disk shim
  }
  void TearDown() override {
    disarm();
    fs::remove_all(dir_.parent_path());
  }
  // Files under dir_ cannot grow past `bytes` until disarm().
  void full_disk(std::size_t bytes) {
    ::setenv("SENSORNET_FULL_DISK_DIR", dir_.c_str(), 1);
    ::setenv("SENSORNET_FULL_DISK_BYTES", std::to_string(bytes).c_str(), 1);
  }
  static void disarm() { ::unsetenv("SENSORNET_FULL_DISK_DIR"); }

  fs::path dir_;
};

TEST_F(AtomicFileTest, ReplacesTheContentWhole) {
  const fs::path file = dir_ / "trajectory.txt";
  write_file(file, "old\n");
  EXPECT_EQ(read_bytes(file), "old\n");
  write_file(file, [](std::ostream& out) { out << "new " << 42 << '\n'; });
  EXPECT_EQ(read_bytes(file), "new 42\n");
  EXPECT_EQ(names_in(dir_), std::vector<std::string>{"trajectory.txt"});
}

TEST_F(AtomicFileTest, AWriterThatThrowsMidwayLeavesTheOldBytesAndNoTemporary) {
  const fs::path file = dir_ / "map.pgm";
  write_file(file, "the old map");
  try {
    AtomicFile f(file);
    f.write("half of the new ");
    EXPECT_TRUE(fs::exists(f.temporary()));
    throw std::runtime_error("the run failed here");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read_bytes(file), "the old map");
  EXPECT_EQ(names_in(dir_), std::vector<std::string>{"map.pgm"});
  // The same through write_file: what the callback wrote before throwing never shows.
  EXPECT_THROW(write_file(file,
                          [](std::ostream& out) {
                            out << "part";
                            throw std::runtime_error("formatting failed");
                          }),
               std::runtime_error);
  EXPECT_EQ(read_bytes(file), "the old map");
  EXPECT_EQ(names_in(dir_), std::vector<std::string>{"map.pgm"});
}

TEST_F(AtomicFileTest, AReaderSeesTheOldOrTheNewBytesNeverAMix) {
  // Rewritten in place, a reader would catch the file empty or half written now and then;
  // renamed into place, every open sees one whole version.
  const fs::path file = dir_ / "global.png";
  const std::string a(300000, 'a');
  const std::string b(100000, 'b');
  write_file(file, a);
  std::atomic<bool> done{false};
  std::size_t reads = 0, mixed = 0;
  std::thread reader([&] {
    while (!done.load()) {
      const std::string seen = read_bytes(file);
      ++reads;
      if (seen != a && seen != b) ++mixed;
    }
  });
  for (int i = 0; i < 40; ++i) write_file(file, i % 2 == 0 ? b : a);
  done = true;
  reader.join();
  EXPECT_GT(reads, 0U);
  EXPECT_EQ(mixed, 0U) << "of " << reads << " reads";
  EXPECT_EQ(names_in(dir_), std::vector<std::string>{"global.png"});
}

TEST_F(AtomicFileTest, AMissingDirectoryIsAnErrorNamingTheFileAndTheReason) {
  const fs::path file = dir_ / "no_such_dir" / "stats.json";
  try {
    write_file(file, "{}\n");
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.error(), ENOENT);
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string() + ": "), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
}

TEST_F(AtomicFileTest, AFileWhereTheDirectoryShouldBeIsAnErrorNamingTheFile) {
  // Unwritable whoever runs it (root writes into a mode 0555 directory).
  write_file(dir_ / "out", "a file, not a directory");
  const fs::path file = dir_ / "out" / "trajectory.txt";
  try {
    write_file(file, "1 2 3 4\n");
    FAIL() << "no error";
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string() + ": "), std::string::npos) << what;
    EXPECT_NE(what.find("Not a directory"), std::string::npos) << what;
  }
  EXPECT_EQ(names_in(dir_), std::vector<std::string>{"out"});
}

TEST_F(AtomicFileTest, AReadOnlyDirectoryIsAnErrorNamingTheFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only directories";
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  const fs::path file = dir_ / "map.yaml";
  try {
    write_file(file, "image: map.pgm\n");
    ADD_FAILURE() << "no error";
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string() + ": "), std::string::npos) << what;
    EXPECT_NE(what.find("Permission denied"), std::string::npos) << what;
  }
  fs::permissions(dir_, fs::perms::owner_all);
}

TEST_F(AtomicFileTest, AFullDiskIsAnErrorNamingTheFileAndLeavesTheOldBytes) {
  const fs::path file = dir_ / "trajectory.txt";
  const std::string old = "0.000000 0.0000000 0.0000000 0.0000000\n";
  write_file(file, old);
  // 1000 bytes fit: write() goes short, then fails (the writer must not take a short
  // write for the end); 0 bytes: the very first write fails (no empty temporary stays).
  for (const std::size_t room : {std::size_t{1000}, std::size_t{0}}) {
    full_disk(room);
    try {
      write_file(file, std::string(20000, 'x'));
      ADD_FAILURE() << "no error with room for " << room << " bytes";
    } catch (const FileError& e) {
      EXPECT_EQ(e.error(), ENOSPC);
      const std::string what = e.what();
      EXPECT_NE(what.find(file.string() + ": cannot write: No space left on device"),
                std::string::npos)
          << what;
    }
    disarm();
    EXPECT_EQ(read_bytes(file), old) << room;
    EXPECT_EQ(names_in(dir_), std::vector<std::string>{"trajectory.txt"}) << room;
  }
  // ... and as much as fits is written when it fits.
  full_disk(1000);
  write_file(file, std::string(1000, 'y'));
  disarm();
  EXPECT_EQ(read_bytes(file), std::string(1000, 'y'));
}

TEST_F(AtomicFileTest, ATemporaryPathIsRenamedOnCommitAndRemovedOtherwise) {
  const fs::path file = dir_ / "robot.mcap";
  write_file(file, "old recording");
  {
    TemporaryPath tmp(file);
    // The writer's own naming rules keep the name: the extension stays last.
    EXPECT_EQ(tmp.path().extension(), ".mcap");
    std::ofstream(tmp.path(), std::ios::binary) << "a recording cut short";
  }
  EXPECT_EQ(read_bytes(file), "old recording");
  EXPECT_EQ(names_in(dir_), std::vector<std::string>{"robot.mcap"});
  {
    TemporaryPath tmp(file);
    std::ofstream(tmp.path(), std::ios::binary) << "new recording";
    tmp.commit();
  }
  EXPECT_EQ(read_bytes(file), "new recording");
  EXPECT_EQ(names_in(dir_), std::vector<std::string>{"robot.mcap"});
}

TEST_F(AtomicFileTest, ADirectoryBuiltAsideIsRenamedIntoPlaceOrTheErrorNamesTheTarget) {
  const fs::path aside = dir_ / "gen-2.tmp";
  fs::create_directories(aside);
  std::ofstream(aside / "a.yaml") << "a";
  sync_path(aside / "a.yaml");
  sync_path(aside);
  rename_durably(aside, dir_ / "gen-2");
  EXPECT_EQ(read_bytes(dir_ / "gen-2" / "a.yaml"), "a");
  EXPECT_EQ(names_in(dir_), std::vector<std::string>{"gen-2"});

  try {
    rename_durably(dir_ / "gone", dir_ / "gen-3");
    FAIL() << "renamed what is not there";
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), dir_ / "gen-3");
    EXPECT_EQ(e.error(), ENOENT);
  }
  try {
    sync_path(dir_ / "gone");
    FAIL() << "synced what is not there";
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), dir_ / "gone");
    EXPECT_EQ(e.error(), ENOENT);
  }
}

TEST_F(AtomicFileTest, TemporariesAreToldApart) {
  AtomicFile f(dir_ / "map.png");
  EXPECT_TRUE(is_temporary(f.temporary().filename().string())) << f.temporary();
  EXPECT_TRUE(is_temporary("trajectory.txt.tmp.123.4.txt"));
  EXPECT_TRUE(is_temporary("Makefile.tmp.1.0"));
  EXPECT_FALSE(is_temporary("trajectory.txt"));
  EXPECT_FALSE(is_temporary("trajectory.txt.tmp.123.4"));  // the extension is missing
  EXPECT_FALSE(is_temporary("a.tmp.x.1"));
  EXPECT_FALSE(is_temporary(".tmp.1.2"));
}

TEST_F(AtomicFileTest, NewFilesGetTheUmasksPermissions) {
  const mode_t old_mask = ::umask(022);
  write_file(dir_ / "stats.json", "{}\n");
  ::umask(old_mask);
  EXPECT_EQ(fs::status(dir_ / "stats.json").permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                fs::perms::others_read);
}

TEST_F(AtomicFileTest, ASymbolicLinkKeepsPointingAtTheNewFile) {
  write_file(dir_ / "real.json", "old");
  fs::create_symlink("real.json", dir_ / "link.json");
  write_file(dir_ / "link.json", "new");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.json"));
  EXPECT_EQ(read_bytes(dir_ / "real.json"), "new");
}

TEST_F(AtomicFileTest, ADeviceIsWrittenStraightTo) {
  write_file("/dev/null", "nothing to replace");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

}  // namespace
}  // namespace sensornet::io

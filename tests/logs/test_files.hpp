#pragma once
// Temp files for the log tests: plain text and gzip written with zlib.

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sensornet/testing/temp_dir.hpp"

namespace sensornet::logs::logtest {

class TempDir : public sensornet::testing::TempDir {
 public:
  TempDir() : sensornet::testing::TempDir("sensornet-logs") {}
  std::filesystem::path file(const std::string& name) const { return path() / name; }
};

inline std::filesystem::path write_plain(const std::filesystem::path& path,
                                         const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

inline std::filesystem::path write_gz(const std::filesystem::path& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  EXPECT_NE(f, nullptr);
  if (f == nullptr) return path;
  EXPECT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  gzclose(f);
  return path;
}

inline std::filesystem::path carmen_dir() { return SENSORNET_CARMEN_DIR; }

}  // namespace sensornet::logs::logtest

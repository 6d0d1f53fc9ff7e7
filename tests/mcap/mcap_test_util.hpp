#pragma once
// Shared by the MCAP and recording tests: deterministic recordings, scratch files.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "sensornet/mcap/reader.hpp"
#include "sensornet/mcap/writer.hpp"

namespace sensornet::mcap::test {

// A fresh directory under the temp dir, named after the test; removed when it goes out of scope.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test =
        info == nullptr ? "x" : std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : test) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() /
            ("sensornet_mcap_" + std::to_string(::getpid()) + "_" + test + "_" + name);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::vector<std::uint8_t> read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_file(const std::filesystem::path& file, const std::uint8_t* data, std::size_t n) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(n));
}

struct Recording {
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Message> messages;  // in write (file) order
};

// `n` messages over `n_channels` channels; payloads start with a unique 8-byte tag (the index)
// so a test can find each one in an uncompressed file. Log times rise with jitter (not
// monotonic) when `jitter` is set.
inline Recording make_recording(std::size_t n, std::size_t n_channels, bool jitter,
                                std::uint32_t seed = 7) {
  Recording r;
  std::mt19937 rng(seed);
  const char* types[] = {"sensornet::msg::LaserScan", "sensornet::msg::RobotPose",
                         "sensornet::msg::OccupancyGrid"};
  for (std::uint16_t i = 0; i < 3; ++i) {
    Schema s;
    s.id = static_cast<std::uint16_t>(i + 1);
    s.name = types[i];
    s.encoding = "omgidl";
    const std::string idl =
        "module sensornet { module msg { struct T" + std::to_string(i) + " { long x; }; }; };\n";
    s.data.assign(idl.begin(), idl.end());
    r.schemas.push_back(s);
  }
  for (std::size_t i = 0; i < n_channels; ++i) {
    Channel c;
    c.id = static_cast<std::uint16_t>(i + 1);
    c.schema_id = static_cast<std::uint16_t>(i % 3 + 1);
    c.topic = "sensornet/topic_" + std::to_string(i);
    c.message_encoding = "cdr";
    c.metadata = {{"reliability", i % 2 == 0 ? "reliable" : "best_effort"},
                  {"durability", "volatile"},
                  {"history_depth", std::to_string(i + 1)}};
    r.channels.push_back(c);
  }
  std::uniform_int_distribution<int> size(0, 300);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> jit(-40'000'000, 40'000'000);
  for (std::size_t i = 0; i < n; ++i) {
    Message m;
    m.channel_id = static_cast<std::uint16_t>(i % n_channels + 1);
    m.sequence = static_cast<std::uint32_t>(i);
    const auto base = static_cast<std::int64_t>(1'700'000'000'000'000'000LL +
                                                10'000'000LL * static_cast<std::int64_t>(i));
    m.log_time = static_cast<Timestamp>(base + (jitter ? jit(rng) : 0));
    m.publish_time = m.log_time - 1000;
    m.data = {0x00, 0x01, 0x00, 0x00};  // a CDR encapsulation header (opaque to MCAP)
    for (int k = 0; k < 8; ++k) m.data.push_back(static_cast<std::uint8_t>(i >> (8 * k)));
    const int extra = size(rng);
    for (int k = 0; k < extra; ++k) m.data.push_back(static_cast<std::uint8_t>(byte(rng)));
    r.messages.push_back(m);
  }
  return r;
}

inline void write_recording(const std::filesystem::path& file, const Recording& r,
                            const WriterOptions& options) {
  Writer w(file, options);
  for (const Schema& s : r.schemas) {
    EXPECT_EQ(w.add_schema(s.name, s.encoding, s.data), s.id);
  }
  for (const Channel& c : r.channels) {
    EXPECT_EQ(w.add_channel(c.schema_id, c.topic, c.message_encoding, c.metadata), c.id);
  }
  for (const Message& m : r.messages) w.write(m);
  w.close();
}

inline std::vector<Message> time_ordered(std::vector<Message> messages) {
  std::stable_sort(messages.begin(), messages.end(),
                   [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
  return messages;
}

inline bool same(const Message& a, const Message& b) {
  return a.channel_id == b.channel_id && a.sequence == b.sequence && a.log_time == b.log_time &&
         a.publish_time == b.publish_time && a.data == b.data;
}

// Names the cases of a suite over the compressions: "zstd", "lz4", "none".
inline const auto kCompressions =
    ::testing::Values(Compression::kZstd, Compression::kLz4, Compression::kNone);
inline std::string compression_case(const ::testing::TestParamInfo<Compression>& info) {
  return info.param == Compression::kNone ? "none" : compression_name(info.param);
}

inline bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

using sensornet::testing::CliRun;
using sensornet::testing::run_command;

}  // namespace sensornet::mcap::test

#include "sensornet/logs/carmen_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "test_files.hpp"

namespace sensornet::logs {
namespace {

using logtest::carmen_dir;
using logtest::TempDir;
using logtest::write_gz;
using logtest::write_plain;

constexpr double kPi = std::numbers::pi;

ScanRecord scan_of(std::string_view line, const ReaderOptions& options = {}) {
  auto entry = parse_line(line, options);
  EXPECT_TRUE(entry.has_value());
  EXPECT_TRUE(entry && std::holds_alternative<ScanRecord>(*entry));
  return std::get<ScanRecord>(*entry);
}

// ROS validity rule, as the header documents it.
bool valid(const LaserScan& s, float r) { return r >= s.range_min && r <= s.range_max; }

TEST(LogsParse, FlaserExactNumbers) {
  ReaderOptions options;
  options.sensor_id = "intel";
  const ScanRecord r = scan_of(
      "FLASER 5 1.0 2.5 81.83 0.5 3.25 1.5 -2.0 0.25 1.4 -2.1 0.26 123.456 myhost 123.5", options);
  EXPECT_EQ(r.type, "FLASER");
  ASSERT_EQ(r.scan.ranges.size(), 5U);
  EXPECT_EQ(r.scan.ranges[0], 1.0F);
  EXPECT_EQ(r.scan.ranges[1], 2.5F);
  EXPECT_EQ(r.scan.ranges[2], 81.83F);
  EXPECT_EQ(r.scan.ranges[3], 0.5F);
  EXPECT_EQ(r.scan.ranges[4], 3.25F);
  EXPECT_EQ(r.pose, (Pose2D{1.5, -2.0, 0.25}));
  EXPECT_EQ(r.odom_pose, (Pose2D{1.4, -2.1, 0.26}));
  EXPECT_EQ(r.timestamp, 123.456);
  EXPECT_EQ(r.logger_timestamp, 123.5);
  EXPECT_EQ(r.host, "myhost");
  EXPECT_EQ(r.scan.header.stamp, (Time{123, 456'000'000}));
  EXPECT_EQ(r.scan.sensor_id, "intel");
  EXPECT_EQ(r.scan.header.frame_id, "laser");
  // 5 beams over 180 degrees.
  EXPECT_FLOAT_EQ(r.scan.angle_min, static_cast<float>(-kPi / 2));
  EXPECT_FLOAT_EQ(r.scan.angle_increment, static_cast<float>(kPi / 4));
  // 81.83 is the no-return code; the others are valid.
  EXPECT_LT(r.scan.range_max, 81.83F);
  EXPECT_GT(r.scan.range_max, 81.82F);
  EXPECT_FALSE(valid(r.scan, r.scan.ranges[2]));
  EXPECT_TRUE(valid(r.scan, r.scan.ranges[1]));
  EXPECT_TRUE(r.scan.intensities.empty());
}

TEST(LogsParse, FlaserBeamGeometry) {
  EXPECT_FLOAT_EQ(flaser_geometry(180).angle_increment, static_cast<float>(kPi / 180));
  EXPECT_FLOAT_EQ(flaser_geometry(181).angle_increment, static_cast<float>(kPi / 180));
  EXPECT_FLOAT_EQ(flaser_geometry(360).angle_increment, static_cast<float>(kPi / 360));
  EXPECT_FLOAT_EQ(flaser_geometry(361).angle_increment, static_cast<float>(kPi / 360));
  EXPECT_FLOAT_EQ(flaser_geometry(91).angle_increment, static_cast<float>(kPi / 90));
  EXPECT_FLOAT_EQ(flaser_geometry(180).angle_min, static_cast<float>(-kPi / 2));
}

TEST(LogsParse, FlaserExplicitMaxRange) {
  ReaderOptions options;
  options.max_range = 50.0F;
  const ScanRecord r = scan_of("FLASER 3 49.9 50 60 0 0 0 0 0 0 1 h 1", options);
  EXPECT_TRUE(valid(r.scan, r.scan.ranges[0]));
  EXPECT_FALSE(valid(r.scan, r.scan.ranges[1]));
  EXPECT_FALSE(valid(r.scan, r.scan.ranges[2]));
  EXPECT_EQ(r.scan.ranges[2], 60.0F);  // raw value kept
}

TEST(LogsParse, FlaserAutoMaxRangeSickMmMode) {
  // Orebro style: mm-mode error codes 32.759..32.767, real readings up to 32.7.
  const ScanRecord r = scan_of("FLASER 3 32.7 32.767 5 0 0 0 0 0 0 1 h 1");
  EXPECT_TRUE(valid(r.scan, r.scan.ranges[0]));
  EXPECT_FALSE(valid(r.scan, r.scan.ranges[1]));
  // Freiburg style: cm mode, long real readings kept.
  const ScanRecord f = scan_of("FLASER 3 73.98 81.91 32.76 0 0 0 0 0 0 1 h 1");
  EXPECT_TRUE(valid(f.scan, f.scan.ranges[0]));
  EXPECT_FALSE(valid(f.scan, f.scan.ranges[1]));
  EXPECT_TRUE(valid(f.scan, f.scan.ranges[2]));
}

TEST(LogsParse, RobotLaser1ExactNumbers) {
  const ScanRecord r = scan_of(
      "ROBOTLASER1 0 -1.5 3.0 0.75 50.0 0.01 0 3 1.0 2.0 50.0 3 10 20 30 "
      "1 2 0.5 1.1 2.1 0.6 0.3 0.1 0.5 0.6 0.7 99.5 host 99.625");
  EXPECT_EQ(r.type, "ROBOTLASER1");
  EXPECT_EQ(r.scan.ranges, (std::vector<float>{1.0F, 2.0F, 50.0F}));
  EXPECT_EQ(r.scan.intensities, (std::vector<float>{10.0F, 20.0F, 30.0F}));
  EXPECT_EQ(r.scan.angle_min, -1.5F);
  EXPECT_EQ(r.scan.angle_increment, 0.75F);
  EXPECT_EQ(r.pose, (Pose2D{1, 2, 0.5}));
  EXPECT_EQ(r.odom_pose, (Pose2D{1.1, 2.1, 0.6}));
  EXPECT_EQ(r.tv, 0.3);
  EXPECT_EQ(r.rv, 0.1);
  EXPECT_EQ(r.timestamp, 99.5);
  EXPECT_EQ(r.logger_timestamp, 99.625);
  EXPECT_EQ(r.host, "host");
  EXPECT_TRUE(valid(r.scan, 2.0F));
  EXPECT_FALSE(valid(r.scan, 50.0F));  // the line's max_range
  // No remissions.
  const ScanRecord n = scan_of(
      "ROBOTLASER1 0 -1.5 3.0 0.75 50.0 0.01 0 2 1.0 2.0 0 "
      "1 2 0.5 1.1 2.1 0.6 0.3 0.1 0.5 0.6 0.7 99.5 host 99.625");
  EXPECT_EQ(n.scan.ranges.size(), 2U);
  EXPECT_TRUE(n.scan.intensities.empty());
}

TEST(LogsParse, OdomExactNumbers) {
  auto entry = parse_line("ODOM 0.600266 -0.032033 -0.354665 0.25 -0.5 0.125 32.9068 nohost 32.9");
  ASSERT_TRUE(entry && std::holds_alternative<OdomRecord>(*entry));
  const auto& o = std::get<OdomRecord>(*entry);
  EXPECT_EQ(o.pose, (Pose2D{0.600266, -0.032033, -0.354665}));
  EXPECT_EQ(o.tv, 0.25);
  EXPECT_EQ(o.rv, -0.5);
  EXPECT_EQ(o.accel, 0.125);
  EXPECT_EQ(o.timestamp, 32.9068);
  EXPECT_EQ(o.logger_timestamp, 32.9);
  EXPECT_EQ(o.host, "nohost");
  const Odometry msg = to_odometry(o, "robot1");
  EXPECT_EQ(msg.robot_id, "robot1");
  EXPECT_EQ(msg.twist.vx, 0.25);
  EXPECT_EQ(msg.twist.omega, -0.5);
  EXPECT_EQ(msg.pose.pose, o.pose);
}

TEST(LogsParse, UnknownTypesAreSkipped) {
  EXPECT_FALSE(parse_line("PARAM robot_frontlaser_offset 0.0 nohost 0"));
  EXPECT_FALSE(parse_line("NEFF 15"));
  EXPECT_FALSE(parse_line("RLASER 2 1 1 0 0 0 0 0 0 1 h 1"));
  EXPECT_FALSE(parse_line("RAWLASER1 0 -1.5 3 1 50 0.01 0 1 1 0 1 h 1"));
  EXPECT_FALSE(parse_line("# comment FLASER"));
  EXPECT_FALSE(parse_line(""));
  EXPECT_FALSE(parse_line("   \r"));
  ReaderOptions no_odom;
  no_odom.read_odometry = false;
  EXPECT_FALSE(parse_line("ODOM 0 0 0 0 0 0 1 h 1", no_odom));
}

TEST(LogsParse, MalformedLinesThrow) {
  EXPECT_THROW(parse_line("FLASER 3 1 2 0 0 0 0 0 0 1 h 1"), std::runtime_error);  // too few
  EXPECT_THROW(parse_line("FLASER 2 1 x 0 0 0 0 0 0 1 h 1"), std::runtime_error);  // nan-text
  EXPECT_THROW(parse_line("FLASER abc"), std::runtime_error);
  EXPECT_THROW(parse_line("FLASER"), std::runtime_error);
  EXPECT_THROW(parse_line("ODOM 0 0 0 0 0 1 h 1"), std::runtime_error);
  EXPECT_THROW(parse_line("ODOM 0 0 0 0 0 0 1.5e h 1"), std::runtime_error);
  EXPECT_THROW(parse_line("ROBOTLASER1 0 -1.5 3.0 0.75 50.0 0.01 0 2 1 2 0"), std::runtime_error);
}

const char* kSmallLog =
    "# message formats defined: PARAM SYNC ODOM FLASER RLASER\n"
    "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
    "\n"
    "ODOM 0 0 0 0 0 0 0.5 h 0.5\n"
    "FLASER 3 1 2 3 0.1 0.2 0.3 0.1 0.2 0.3 1.0 h 1.0\n"
    "NEFF 15\n"
    "RLASER 2 1 1 0 0 0 0 0 0 1 h 1\n"
    "ODOM 0.5 0 0 0 0 0 1.5 h 1.5\n"
    "FLASER 3 4 5 6 0.4 0.5 0.6 0.4 0.5 0.6 2.0 h 2.0\n";

TEST(LogsReader, SkipsAndCountsOtherTypes) {
  TempDir dir;
  CarmenReader reader(write_plain(dir.file("small.log"), kSmallLog));
  std::vector<LogEntry> entries;
  while (auto e = reader.next()) entries.push_back(std::move(*e));
  ASSERT_EQ(entries.size(), 4U);
  EXPECT_TRUE(std::holds_alternative<OdomRecord>(entries[0]));
  ASSERT_TRUE(std::holds_alternative<ScanRecord>(entries[1]));
  const auto& s0 = std::get<ScanRecord>(entries[1]);
  const auto& s1 = std::get<ScanRecord>(entries[3]);
  EXPECT_EQ(s0.index, 0U);
  EXPECT_EQ(s0.line, 5U);
  EXPECT_EQ(s1.index, 1U);
  EXPECT_EQ(s1.line, 9U);
  EXPECT_EQ(std::get<OdomRecord>(entries[2]).index, 1U);
  const LogStats& st = reader.stats();
  EXPECT_EQ(st.lines, 9U);
  EXPECT_EQ(st.scans, 2U);
  EXPECT_EQ(st.odometry, 2U);
  EXPECT_EQ(st.skipped, 5U);
  EXPECT_EQ(st.malformed, 0U);
  EXPECT_EQ(st.skipped_by_type.at("#"), 1U);
  EXPECT_EQ(st.skipped_by_type.at("PARAM"), 1U);
  EXPECT_EQ(st.skipped_by_type.at(""), 1U);
  EXPECT_EQ(st.skipped_by_type.at("NEFF"), 1U);
  EXPECT_EQ(st.skipped_by_type.at("RLASER"), 1U);
  EXPECT_TRUE(st.first_error.empty());
  EXPECT_TRUE(st.stream_error.empty());
  EXPECT_TRUE(reader.timestamps_increasing());
  EXPECT_TRUE(reader.at_end());
  EXPECT_FALSE(reader.progress().compressed);
  EXPECT_DOUBLE_EQ(reader.progress().fraction(), 1.0);
}

TEST(LogsReader, NextScanPassesOverOdometry) {
  TempDir dir;
  CarmenReader reader(write_plain(dir.file("small.log"), kSmallLog));
  auto a = reader.next_scan();
  auto b = reader.next_scan();
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(reader.next_scan());
  EXPECT_EQ(a->pose, (Pose2D{0.1, 0.2, 0.3}));
  EXPECT_EQ(b->scan.ranges, (std::vector<float>{4, 5, 6}));
  EXPECT_EQ(reader.stats().odometry, 2U);
}

const char* kBadLog =
    "FLASER 3 1 2 3 0 0 0 0 0 0 1.0 h 1.0\n"
    "PARAM x 1 h 0\n"
    "FLASER 3 1 2 0 0 0 0 0 0 2.0 h 2.0\n"  // line 3: one range short
    "FLASER 3 1 2 3 0 0 0 0 0 0 3.0 h 3.0\n"
    "ODOM 0 0 zero 0 0 0 4 h 4\n"            // line 5: not a number
    "FLASER 3 1 2 3 0 0 0 0 0 0 5.0 h 5.0";  // no final newline

TEST(LogsReader, MalformedSkippedByDefault) {
  TempDir dir;
  const auto path = write_plain(dir.file("bad.log"), kBadLog);
  CarmenReader reader(path);
  std::vector<double> stamps;
  while (auto s = reader.next_scan()) stamps.push_back(s->timestamp);
  EXPECT_EQ(stamps, (std::vector<double>{1.0, 3.0, 5.0}));
  EXPECT_EQ(reader.stats().malformed, 2U);
  EXPECT_EQ(reader.stats().lines, 6U);
  const std::string& err = reader.stats().first_error;
  EXPECT_NE(err.find(path.string() + ":3:"), std::string::npos) << err;
  EXPECT_NE(err.find("FLASER"), std::string::npos) << err;
  EXPECT_TRUE(reader.stats().stream_error.empty());
}

TEST(LogsReader, MalformedThrowsWithFileAndLine) {
  TempDir dir;
  const auto path = write_plain(dir.file("bad.log"), kBadLog);
  ReaderOptions options;
  options.on_malformed = MalformedPolicy::kThrow;
  CarmenReader reader(path, options);
  ASSERT_TRUE(reader.next_scan());
  try {
    reader.next_scan();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":3: FLASER: expected 14 fields"),
              std::string::npos)
        << e.what();
  }
  ASSERT_TRUE(reader.next_scan());  // line 4 still readable
  try {
    reader.next();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":5: ODOM: field 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'zero'"), std::string::npos) << e.what();
  }
}

TEST(LogsReader, MissingFileThrows) {
  EXPECT_THROW(CarmenReader("/nonexistent/dir/none.log"), std::runtime_error);
}

std::string many_scans(int count) {
  std::ostringstream out;
  out << "# generated\n";
  for (int i = 0; i < count; ++i) {
    out << "ODOM " << i * 0.1 << " 0 0 0 0 0 " << i << ".25 h " << i << ".25\n";
    out << "FLASER 180";
    for (int b = 0; b < 180; ++b) out << ' ' << (1 + (i * 7 + b * 13) % 500) * 0.01;
    out << ' ' << i * 0.1 << " 0 " << i * 0.01 << ' ' << i * 0.1 << " 0 " << i * 0.01 << ' ' << i
        << ".5 host " << i << ".5\n";
  }
  return out.str();
}

void expect_same(const ScanLog& a, const ScanLog& b) {
  ASSERT_EQ(a.scans.size(), b.scans.size());
  ASSERT_EQ(a.odometry.size(), b.odometry.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    EXPECT_EQ(a.scans[i].scan, b.scans[i].scan);
    EXPECT_EQ(a.scans[i].pose, b.scans[i].pose);
    EXPECT_EQ(a.scans[i].odom_pose, b.scans[i].odom_pose);
    EXPECT_EQ(a.scans[i].timestamp, b.scans[i].timestamp);
    EXPECT_EQ(a.scans[i].line, b.scans[i].line);
  }
  for (std::size_t i = 0; i < a.odometry.size(); ++i) {
    EXPECT_EQ(a.odometry[i].pose, b.odometry[i].pose);
    EXPECT_EQ(a.odometry[i].timestamp, b.odometry[i].timestamp);
  }
}

TEST(LogsReader, GzipAndPlainGiveIdenticalOutput) {
  TempDir dir;
  const std::string text = many_scans(200);
  const auto plain = write_plain(dir.file("log.txt"), text);
  const auto gz = write_gz(dir.file("log.txt.gz"), text);
  ASSERT_LT(std::filesystem::file_size(gz), std::filesystem::file_size(plain));
  const ScanLog a = read_log(plain);
  const ScanLog b = read_log(gz);
  EXPECT_EQ(a.scans.size(), 200U);
  expect_same(a, b);
  EXPECT_EQ(a.stats.skipped, 1U);
  EXPECT_EQ(b.stats.skipped, 1U);
  EXPECT_TRUE(b.timestamps_increasing);

  // Progress: compressed offsets for .gz, monotonic, complete at the end.
  CarmenReader reader(gz);
  EXPECT_TRUE(reader.progress().compressed || reader.progress().bytes_read == 0);
  uint64_t last = 0;
  while (reader.next()) {
    const Progress p = reader.progress();
    EXPECT_TRUE(p.compressed);
    EXPECT_GE(p.bytes_read, last);
    EXPECT_LE(p.bytes_read, p.total_bytes);
    last = p.bytes_read;
  }
  EXPECT_EQ(reader.progress().total_bytes, std::filesystem::file_size(gz));
  EXPECT_DOUBLE_EQ(reader.progress().fraction(), 1.0);
  EXPECT_EQ(reader.progress().uncompressed_bytes, text.size());
}

TEST(LogsReader, TruncatedGzipKeepsWhatCameBefore) {
  TempDir dir;
  const std::string text = many_scans(400);
  const auto gz = write_gz(dir.file("log.gz"), text);
  const auto full = std::filesystem::file_size(gz);
  std::filesystem::resize_file(gz, full / 2);
  const ScanLog whole = read_log(write_plain(dir.file("log.txt"), text));

  CarmenReader reader(gz);
  std::vector<ScanRecord> scans;
  while (auto s = reader.next_scan()) scans.push_back(std::move(*s));
  EXPECT_GT(scans.size(), 50U);
  EXPECT_LT(scans.size(), 400U);
  for (std::size_t i = 0; i < scans.size(); ++i) EXPECT_EQ(scans[i].scan, whole.scans[i].scan);
  EXPECT_EQ(reader.stats().malformed, 0U);  // the cut line is not blamed on the log's format
  const std::string& err = reader.stats().stream_error;
  EXPECT_NE(err.find(gz.string()), std::string::npos) << err;
  EXPECT_NE(err.find("byte offset"), std::string::npos) << err;
  EXPECT_FALSE(reader.next());

  ReaderOptions strict;
  strict.on_malformed = MalformedPolicy::kThrow;
  CarmenReader strict_reader(gz, strict);
  std::size_t n = 0;
  EXPECT_THROW(
      {
        while (strict_reader.next_scan()) ++n;
      },
      std::runtime_error);
  EXPECT_EQ(n, scans.size());
}

TEST(LogsReader, NonIncreasingTimestampsFlagged) {
  TempDir dir;
  const auto path = write_plain(dir.file("zero.log"),
                                "FLASER 1 1 0 0 0 0 0 0 0 h 0\n"
                                "FLASER 1 1 0 0 0 0 0 0 0 h 0\n"
                                "FLASER 1 1 0 0 0 0 0 0 1 h 0\n");
  CarmenReader reader(path);
  auto a = reader.next_scan();
  ASSERT_TRUE(a);
  EXPECT_TRUE(a->stamp_in_order);
  EXPECT_TRUE(reader.timestamps_increasing());
  auto b = reader.next_scan();
  ASSERT_TRUE(b);
  EXPECT_FALSE(b->stamp_in_order);
  EXPECT_FALSE(reader.timestamps_increasing());
  auto c = reader.next_scan();
  ASSERT_TRUE(c);
  EXPECT_TRUE(c->stamp_in_order);
  EXPECT_FALSE(reader.timestamps_increasing());  // sticky
  EXPECT_EQ(reader.stats().stamp_anomalies, 1U);
}

// --- the real logs ---------------------------------------------------------------------

struct RealLog {
  const char* file;
  std::size_t scans;
  std::size_t odometry;
  std::size_t beams;
  bool increasing;
  std::size_t stamp_anomalies;  // scans whose timestamp is not > the previous scan's
};

void PrintTo(const RealLog& log, std::ostream* os) { *os << log.file; }

class LogsRealData : public ::testing::TestWithParam<RealLog> {};

TEST_P(LogsRealData, CountsBeamsAndTimestamps) {
  const RealLog& expect = GetParam();
  const auto path = carmen_dir() / expect.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << "missing " << path;
  const ScanLog log = read_log(path);
  EXPECT_EQ(log.scans.size(), expect.scans);
  EXPECT_EQ(log.odometry.size(), expect.odometry);
  EXPECT_EQ(log.stats.malformed, 0U) << log.stats.first_error;
  EXPECT_TRUE(log.stats.stream_error.empty()) << log.stats.stream_error;
  EXPECT_EQ(log.timestamps_increasing, expect.increasing);
  EXPECT_EQ(log.stats.stamp_anomalies, expect.stamp_anomalies);
  for (const ScanRecord& s : log.scans) {
    ASSERT_EQ(s.scan.ranges.size(), expect.beams) << "line " << s.line;
    EXPECT_FLOAT_EQ(s.scan.angle_min, static_cast<float>(-kPi / 2));
  }
  for (std::size_t i = 0; i < log.scans.size(); ++i) EXPECT_EQ(log.scans[i].index, i);
}

INSTANTIATE_TEST_SUITE_P(
    Logs, LogsRealData,
    // Freiburg's scans have 360 beams (0.5 deg), not the 180 of the data README. The
    // Intel corrected log has 4 timestamps that step backwards (its noisy log does not);
    // Orebro's are all 0.
    ::testing::Values(RealLog{"intel-corrected.log.gz", 910, 14541, 180, false, 4},
                      RealLog{"intel-noisy.log.gz", 910, 910, 180, true, 0},
                      RealLog{"freiburg-101-corrected.log.gz", 292, 4569, 360, true, 0},
                      RealLog{"freiburg-101-noisy.log.gz", 292, 292, 360, true, 0},
                      RealLog{"orebro-corrected.log.gz", 237, 255, 181, false, 236},
                      RealLog{"orebro-noisy.log.gz", 237, 237, 181, false, 236}),
    [](const ::testing::TestParamInfo<RealLog>& p) {
      std::string name = p.param.file;
      name = name.substr(0, name.find('.'));
      for (char& c : name) {
        if (c == '-') c = '_';
      }
      return name;
    });

TEST(LogsRealData, NoReturnReadingsAreOutOfRange) {
  const auto intel = carmen_dir() / "intel-corrected.log.gz";
  const auto orebro = carmen_dir() / "orebro-corrected.log.gz";
  const auto freiburg = carmen_dir() / "freiburg-101-corrected.log.gz";
  ASSERT_TRUE(std::filesystem::exists(intel)) << "missing " << intel;
  const auto count = [](const std::filesystem::path& path, std::size_t& invalid,
                        std::size_t& valid_over_30) {
    invalid = valid_over_30 = 0;
    for (const ScanRecord& s : read_log(path).scans) {
      for (const float r : s.scan.ranges) {
        if (!valid(s.scan, r)) {
          ++invalid;
        } else if (r > 30.0F) {
          ++valid_over_30;
        }
      }
    }
  };
  std::size_t invalid = 0;
  std::size_t long_valid = 0;
  count(intel, invalid, long_valid);
  EXPECT_EQ(invalid, 4172U);  // every 81.83
  EXPECT_EQ(long_valid, 0U);
  count(orebro, invalid, long_valid);
  EXPECT_EQ(invalid, 33U + 465U + 7U + 463U);  // 32.759, 32.763, 32.765, 32.767
  count(freiburg, invalid, long_valid);
  EXPECT_EQ(invalid, 12550U + 5U);  // 81.91 and 81.83
  EXPECT_GT(long_valid, 100U);      // real long readings (40..74 m) are kept
}

TEST(LogsRealData, NoisyLogMatchesReferenceTimestamps) {
  const auto log_path = carmen_dir() / "intel-noisy.log.gz";
  const auto ref_path = carmen_dir() / "intel-noisy.ref.txt";
  ASSERT_TRUE(std::filesystem::exists(log_path)) << "missing " << log_path;
  std::ifstream ref(ref_path);
  CarmenReader reader(log_path);
  std::string line;
  std::size_t n = 0;
  while (std::getline(ref, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    double t = 0;
    in >> t;
    auto scan = reader.next_scan();
    ASSERT_TRUE(scan);
    EXPECT_NEAR(scan->timestamp, t, 1e-6);
    ++n;
  }
  EXPECT_EQ(n, 910U);
  EXPECT_FALSE(reader.next_scan());
}

}  // namespace
}  // namespace sensornet::logs

namespace sensornet::logs {
namespace {

// The CSM/MbICP scan-matching log writes "timestamp logger_timestamp host": read both orders.
TEST(LogsCarmenReaderHostOrder, LoggerTimestampBeforeHostIsAccepted) {
  const auto rec = parse_line("FLASER 3 1.0 2.0 3.0 0.5 0.25 0.1 0 0 0 12.5 13.5 laserazosSM3", {});
  ASSERT_TRUE(rec.has_value());
  const auto* scan = std::get_if<ScanRecord>(&*rec);
  ASSERT_NE(scan, nullptr);
  EXPECT_EQ(scan->host, "laserazosSM3");
  EXPECT_DOUBLE_EQ(scan->timestamp, 12.5);
  EXPECT_DOUBLE_EQ(scan->logger_timestamp, 13.5);
  EXPECT_EQ(scan->scan.ranges.size(), 3U);
}

TEST(LogsCarmenReaderHostOrder, TheCsmLogReadsAll778Scans) {
  CarmenReader reader(SENSORNET_CARMEN_DIR "/../icp/laserazosSM3.log.gz");
  std::size_t n = 0;
  while (reader.next_scan()) ++n;
  EXPECT_EQ(n, 778U);
  EXPECT_EQ(reader.stats().malformed, 0U);
}

}  // namespace
}  // namespace sensornet::logs

namespace sensornet::logs {
namespace {

TEST(LogsParse, ParamLinesOnlyWhenAsked) {
  const std::string line =
      "PARAM robot_frontlaser_offset -0.04 1071078718.462495 merci 1071078718.4";
  EXPECT_FALSE(parse_line(line).has_value());  // skipped by default, as before
  ReaderOptions options;
  options.read_params = true;
  const auto entry = parse_line(line, options);
  ASSERT_TRUE(entry && std::holds_alternative<ParamRecord>(*entry));
  const auto& p = std::get<ParamRecord>(*entry);
  EXPECT_EQ(p.name, "robot_frontlaser_offset");
  EXPECT_EQ(p.value, "-0.04");
  EXPECT_DOUBLE_EQ(p.timestamp, 1071078718.462495);
  // Old logs have no time fields; a PARAM without a value is malformed.
  const auto bare = parse_line("PARAM robot_use_laser on", options);
  ASSERT_TRUE(bare && std::holds_alternative<ParamRecord>(*bare));
  EXPECT_EQ(std::get<ParamRecord>(*bare).value, "on");
  EXPECT_THROW(parse_line("PARAM lonely", options), std::runtime_error);
}

TEST(LogsRead, RawBenchmarkLogsKeepOdometryParamsAndUnixStamps) {
  ReaderOptions options;
  options.read_params = true;
  const ScanLog fr =
      read_log(carmen_dir().parent_path() / "benchmark" / "fr079-raw.log.gz", options);
  EXPECT_EQ(fr.scans.size(), 4934U);
  EXPECT_EQ(fr.odometry.size(), 8951U);
  EXPECT_EQ(fr.params.size(), 187U);
  EXPECT_EQ(fr.stats.malformed, 0U);
  EXPECT_EQ(fr.scans.front().scan.ranges.size(), 360U);
  const ScanLog intel = read_log(carmen_dir().parent_path() / "benchmark" / "intel-raw.log.gz");
  EXPECT_EQ(intel.scans.size(), 13631U);
  EXPECT_EQ(intel.odometry.size(), 26915U);
  // Unix time to the microsecond survives (a double holds 976052905.167303 exactly enough).
  bool found = false;
  for (const auto& s : intel.scans) {
    if (std::fabs(s.timestamp - 976052905.167303) < 5e-7) found = true;
  }
  EXPECT_TRUE(found);
  EXPECT_NEAR(intel.scans.front().scan.header.stamp.seconds(), intel.scans.front().timestamp, 1e-6);
}

}  // namespace
}  // namespace sensornet::logs

#include "sensornet/logs/log_lidar_source.hpp"

#include <gtest/gtest.h>

#include "test_files.hpp"

namespace sensornet::logs {
namespace {

using namespace std::chrono_literals;
using logtest::carmen_dir;
using logtest::TempDir;
using logtest::write_plain;

TEST(LogsLidarSource, ScansInFileOrderThenFinished) {
  TempDir dir;
  const auto path = write_plain(dir.file("src.log"),
                                "PARAM a 1 h 0\n"
                                "FLASER 3 1 2 3 0 0 0 0 0 0 1.0 h 1.0\n"
                                "ODOM 0 0 0 0 0 0 1.5 h 1.5\n"
                                "FLASER 3 1 2 0 0 0 0 0 0 2.0 h 2.0\n"  // malformed: a range short
                                "FLASER 3 4 5 6 1 2 3 0 0 0 3.0 h 3.0\n");
  ReaderOptions options;
  options.sensor_id = "log0";
  options.on_malformed = MalformedPolicy::kThrow;  // forced to skip by the source
  LogLidarSource source(path, options);
  const lidar::LidarInfo info = source.info();
  EXPECT_EQ(info.model, "carmen-log");
  EXPECT_EQ(info.serial, path.string());
  EXPECT_EQ(info.beams, 3U);
  EXPECT_FLOAT_EQ(info.angle_increment, 3.14159265F / 2.0F);
  EXPECT_FALSE(source.finished());

  auto a = source.next(0ms);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->sensor_id, "log0");
  EXPECT_EQ(a->ranges, (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(source.last_record()->index, 0U);
  auto b = source.next(0ms);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->ranges, (std::vector<float>{4, 5, 6}));
  EXPECT_EQ(b->header.stamp, (Time{3, 0}));
  EXPECT_EQ(source.last_record()->pose, (Pose2D{1, 2, 3}));
  EXPECT_FALSE(source.next(0ms));
  EXPECT_TRUE(source.finished());
  EXPECT_FALSE(source.next(0ms));
  const lidar::LidarStats stats = source.stats();
  EXPECT_EQ(stats.scans, 2U);
  EXPECT_EQ(stats.bad_frames, 1U);
  EXPECT_NE(stats.last_error.find(":4:"), std::string::npos) << stats.last_error;
}

TEST(LogsLidarSource, EmptyLogIsFinishedAtOnce) {
  TempDir dir;
  LogLidarSource source(write_plain(dir.file("empty.log"), "# nothing\n"));
  EXPECT_TRUE(source.finished());
  EXPECT_EQ(source.info().beams, 0U);
  EXPECT_FALSE(source.next(0ms));
}

TEST(LogsLidarSource, IntelLog) {
  const auto path = carmen_dir() / "intel-corrected.log.gz";
  ASSERT_TRUE(std::filesystem::exists(path)) << "missing " << path;
  LogLidarSource source(path);
  EXPECT_EQ(source.info().beams, 180U);
  uint64_t n = 0;
  uint64_t out_of_order = 0;
  while (auto scan = source.next(100ms)) {
    ASSERT_EQ(source.last_record()->index, n);  // file order
    EXPECT_EQ(scan->header.stamp, Time::from_seconds(source.last_record()->timestamp));
    if (!source.last_record()->stamp_in_order) ++out_of_order;
    ++n;
  }
  EXPECT_EQ(n, 910U);
  EXPECT_EQ(out_of_order, 4U);  // the real log steps back 4 times
  EXPECT_TRUE(source.finished());
  EXPECT_EQ(source.stats().scans, 910U);
  EXPECT_DOUBLE_EQ(source.progress().fraction(), 1.0);
}

}  // namespace
}  // namespace sensornet::logs

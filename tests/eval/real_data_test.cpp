// The reference trajectories of data/carmen (data/README.md).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "sensornet/eval/evaluate.hpp"
#include "sensornet/eval/trajectory.hpp"

namespace sensornet::eval {
namespace {

std::filesystem::path ref_file(const std::string& building) {
  return std::filesystem::path(SENSORNET_DATA_DIR) / "carmen" / (building + "-noisy.ref.txt");
}

#define REQUIRE_DATA(path)                                                       \
  do {                                                                           \
    ASSERT_TRUE(std::filesystem::exists(path)) << "missing " << (path).string(); \
  } while (0)

TEST(EvalRealData, IntelAgainstItselfIsZero) {
  const auto file = ref_file("intel");
  REQUIRE_DATA(file);
  const Trajectory ref = read_trajectory(file);
  ASSERT_EQ(ref.poses.size(), 910U);
  const TrajEvaluation e = evaluate(ref, ref);
  EXPECT_EQ(e.association.method, AssociationMethod::kTimestamp);
  EXPECT_TRUE(e.association.notice.empty()) << e.association.notice;
  EXPECT_EQ(e.association.pairs.size(), 910U);
  EXPECT_NEAR(e.ate.rmse, 0.0, 1e-9);
  EXPECT_NEAR(e.ate.max, 0.0, 1e-9);
  EXPECT_NEAR(e.ate.heading_rmse_deg, 0.0, 1e-7);
  ASSERT_EQ(e.rpe.size(), 3U);
  for (const RpeResult& r : e.rpe) {
    EXPECT_EQ(r.pairs, 910U - r.k);
    EXPECT_EQ(r.trans_max, 0.0);
    EXPECT_EQ(r.rot_max_deg, 0.0);
  }
}

TEST(EvalRealData, FreiburgHas292PosesPairedByTimestamp) {
  const auto file = ref_file("freiburg-101");
  REQUIRE_DATA(file);
  const Trajectory ref = read_trajectory(file);
  EXPECT_EQ(ref.poses.size(), 292U);
  const TrajEvaluation e = evaluate(ref, ref);
  EXPECT_EQ(e.association.method, AssociationMethod::kTimestamp);
  EXPECT_EQ(e.association.pairs.size(), 292U);
  EXPECT_NEAR(e.ate.rmse, 0.0, 1e-9);
}

TEST(EvalRealData, OrebroHas237PosesPairedByOrder) {
  const auto file = ref_file("orebro");
  REQUIRE_DATA(file);
  const Trajectory ref = read_trajectory(file);
  EXPECT_EQ(ref.poses.size(), 237U);
  const TrajEvaluation e = evaluate(ref, ref);
  EXPECT_EQ(e.association.method, AssociationMethod::kOrder);
  EXPECT_TRUE(e.association.same_count);
  EXPECT_EQ(e.association.pairs.size(), 237U);
  EXPECT_NE(e.association.notice.find("fell back to scan order"), std::string::npos);
  EXPECT_NE(e.association.notice.find(file.string() + ":3: timestamp 0 repeats"),
            std::string::npos)
      << e.association.notice;  // line 1 is the header comment
  EXPECT_NEAR(e.ate.rmse, 0.0, 1e-9);
}

TEST(EvalRealData, ShiftedIntelIsRealignedAndRpeSeesNoChange) {
  const auto file = ref_file("intel");
  REQUIRE_DATA(file);
  const Trajectory ref = read_trajectory(file);
  Trajectory est = ref;
  const Rigid2 moved{0.7, -12.0, 3.5};
  for (auto& p : est.poses) p = moved.apply(p);
  const TrajEvaluation e = evaluate(est, ref);
  EXPECT_NEAR(e.ate.rmse, 0.0, 1e-8);
  EXPECT_GT(e.ate.unaligned_rmse, 5.0);
  for (const RpeResult& r : e.rpe) EXPECT_NEAR(r.trans_max, 0.0, 1e-8) << r.k;
}

}  // namespace
}  // namespace sensornet::eval

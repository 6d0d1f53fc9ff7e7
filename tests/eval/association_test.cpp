#include "sensornet/eval/association.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "eval_test_util.hpp"

namespace sensornet::eval {
namespace {

using testing::make_trajectory;

std::vector<StampedPose> line_at(const std::vector<double>& stamps) {
  std::vector<StampedPose> poses;
  for (const double t : stamps) poses.push_back({t, t * 2.0, 1.0, 0.0});
  return poses;
}

TEST(EvalAssociation, ByTimestampWithAPoseMissingInEst) {
  const Trajectory ref =
      make_trajectory("ref.txt", line_at({0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9}));
  // EST lacks 0.5; its other stamps jitter, within 1 ms except 0.8 (2 ms late).
  const Trajectory est =
      make_trajectory("est.txt", line_at({0.0004, 0.1, 0.1996, 0.3, 0.4, 0.6, 0.7, 0.802, 0.9}));
  const Association a = associate(est, ref);
  EXPECT_EQ(a.method, AssociationMethod::kTimestamp);
  EXPECT_TRUE(a.notice.empty()) << a.notice;
  ASSERT_EQ(a.pairs.size(), 8U);
  const std::vector<std::pair<std::size_t, std::size_t>> expected{{0, 0}, {1, 1}, {2, 2}, {3, 3},
                                                                  {4, 4}, {5, 6}, {6, 7}, {8, 9}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(a.pairs[i].est, expected[i].first) << i;
    EXPECT_EQ(a.pairs[i].ref, expected[i].second) << i;
  }
  EXPECT_EQ(a.unmatched_est, 1U);  // 0.802
  EXPECT_EQ(a.unmatched_ref, 2U);  // 0.5 and 0.8
  EXPECT_NE(a.detail.find("by timestamp"), std::string::npos) << a.detail;

  // A wider window takes 0.802 too.
  EXPECT_EQ(associate(est, ref, {.tolerance = 0.005}).pairs.size(), 9U);
}

TEST(EvalAssociation, EachReferencePoseIsUsedAtMostOnce) {
  const Trajectory ref = make_trajectory("ref.txt", line_at({1.0002, 1.1, 1.2}));
  // Both 1.0000 and 1.0004 are within 1 ms of 1.0002 only.
  const Trajectory est = make_trajectory("est.txt", line_at({1.0, 1.0004, 1.2}));
  const Association a = associate(est, ref);
  ASSERT_EQ(a.pairs.size(), 2U);
  EXPECT_EQ(a.pairs[0].est, 0U);
  EXPECT_EQ(a.pairs[0].ref, 0U);
  EXPECT_EQ(a.pairs[1].est, 2U);
  EXPECT_EQ(a.pairs[1].ref, 2U);
  EXPECT_EQ(a.unmatched_est, 1U);
}

TEST(EvalAssociation, AllZeroTimestampsFallBackToScanOrderWithNotice) {
  // Like the Örebro log: every timestamp is 0.
  const Trajectory ref = make_trajectory("orebro-ref.txt", line_at({0, 0, 0, 0, 0}));
  const Trajectory est = make_trajectory("est.txt", line_at({0, 0, 0, 0, 0}));
  const Association a = associate(est, ref);
  EXPECT_EQ(a.method, AssociationMethod::kOrder);
  EXPECT_TRUE(a.same_count);
  ASSERT_EQ(a.pairs.size(), 5U);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(a.pairs[i].est, i);
    EXPECT_EQ(a.pairs[i].ref, i);
  }
  EXPECT_NE(a.notice.find("association fell back to scan order"), std::string::npos) << a.notice;
  // The reason names the file and line of the first repeated timestamp.
  EXPECT_NE(a.notice.find("est.txt:2: timestamp 0 repeats"), std::string::npos) << a.notice;
  EXPECT_NE(a.detail.find("same count"), std::string::npos) << a.detail;
}

TEST(EvalAssociation, ScanOrderWithDifferentCountsUsesTheShorterPrefix) {
  const Trajectory ref = make_trajectory("ref.txt", line_at({0, 0, 0, 0, 0, 0, 0}));
  const Trajectory est = make_trajectory("est.txt", line_at({0, 1, 2, 3, 4}));  // increasing
  const Association a = associate(est, ref);
  EXPECT_EQ(a.method, AssociationMethod::kOrder);
  EXPECT_FALSE(a.same_count);
  EXPECT_EQ(a.pairs.size(), 5U);
  EXPECT_EQ(a.pairs.back().ref, 4U);
  EXPECT_EQ(a.unmatched_est, 0U);
  EXPECT_EQ(a.unmatched_ref, 2U);
  EXPECT_NE(a.notice.find("ref.txt:2:"), std::string::npos) << a.notice;
  EXPECT_NE(a.detail.find("shorter prefix"), std::string::npos) << a.detail;
  EXPECT_NE(a.detail.find("EST has 5, REF has 7"), std::string::npos) << a.detail;
}

TEST(EvalAssociation, DecreasingTimestampsFallBackToo) {
  const Trajectory ref = make_trajectory("ref.txt", line_at({0, 1, 2}));
  const Trajectory est = make_trajectory("est.txt", line_at({0, 2, 1}));
  const Association a = associate(est, ref);
  EXPECT_EQ(a.method, AssociationMethod::kOrder);
  EXPECT_NE(a.notice.find("est.txt:3: timestamp 1 is before the previous one (2)"),
            std::string::npos)
      << a.notice;
}

TEST(EvalAssociation, ByOrderOnRequestHasNoNotice) {
  const Trajectory ref = make_trajectory("ref.txt", line_at({0, 1, 2}));
  const Trajectory est = make_trajectory("est.txt", line_at({5, 6, 7}));
  EXPECT_TRUE(associate(est, ref).pairs.empty());  // by timestamp: nothing within 1 ms
  const Association a = associate(est, ref, {.by_order = true});
  EXPECT_EQ(a.method, AssociationMethod::kOrder);
  EXPECT_EQ(a.pairs.size(), 3U);
  EXPECT_TRUE(a.notice.empty()) << a.notice;
  EXPECT_THROW(associate(est, ref, {.tolerance = -1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace sensornet::eval

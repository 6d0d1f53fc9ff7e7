// The relations plot: the colour scale, and each relation's dot drawn at its second pose in
// its error's colour, read back from the PNG.

#include "sensornet/eval/relations_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

#include "eval_test_util.hpp"

namespace sensornet::eval {
namespace {

TEST(EvalRelationsPlot, ColoursGoFromGreenThroughYellowToRedOnALogScale) {
  const RelationsPlotOptions o;  // 1 cm .. 1 m
  const Bgr low = error_colour(0.001, o);
  const Bgr mid = error_colour(0.1, o);
  const Bgr high = error_colour(5.0, o);
  EXPECT_GT(low.g, 150);
  EXPECT_EQ(low.r, 0);
  EXPECT_GT(mid.g, 150);
  EXPECT_GT(mid.r, 150);
  EXPECT_EQ(high.g, 0);
  EXPECT_GT(high.r, 200);
  // Monotonic in red, then falling in green: every error has one colour.
  const Bgr a = error_colour(0.03, o);
  const Bgr b = error_colour(0.3, o);
  EXPECT_LT(low.r, a.r);
  EXPECT_LT(a.r, mid.r);
  EXPECT_GT(mid.g, b.g);
  EXPECT_GT(b.g, high.g);
}

TEST(EvalRelationsPlot, EachRelationIsDrawnAtItsSecondPoseInItsErrorsColour) {
  // Straight along x, 1 m apart; the estimate's pose 4 is 0.5 m off to the side.
  std::vector<StampedPose> poses;
  for (int i = 0; i <= 8; ++i) poses.push_back({0.1 * i, 1.0 * i, i == 4 ? 0.5 : 0.0, 0.0});
  const Trajectory trajectory = testing::make_trajectory("side.txt", poses);
  Relations relations;
  relations.name = "rel.txt";
  for (int i = 0; i < 8; ++i)
    relations.relations.push_back({0.1 * i, 0.1 * (i + 1), 1.0, 0.0, 0.0});
  const RelationsEvaluation e = evaluate_relations(trajectory, relations);
  ASSERT_EQ(e.errors.size(), 8U);
  testing::TempDir dir;
  RelationsPlotOptions o;
  o.metres_per_pixel = 0.02;
  const auto png = dir.path() / "plot.png";
  write_relations_plot(trajectory, e, png, o);
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  // The lowest pose's row: the bottom margin above the image's last row.
  const auto at = [&](double x, double y) {
    const int px = static_cast<int>(std::lround(x / o.metres_per_pixel)) + o.margin_px;
    const int py =
        image.rows - 1 - o.margin_px - static_cast<int>(std::lround(y / o.metres_per_pixel));
    return image.at<cv::Vec3b>(py, px);
  };
  // Relation 3 -> 4 ends at the displaced pose: off by ~0.5 m; relation 6 -> 7 is exact.
  const double worst = e.errors[3].trans;
  ASSERT_GT(worst, 0.4);
  const Bgr bad = error_colour(worst, o);
  const Bgr good = error_colour(e.errors[6].trans, o);
  const cv::Vec3b p4 = at(4.0, 0.5);
  const cv::Vec3b p7 = at(7.0, 0.0);
  EXPECT_NEAR(p4[2], bad.r, 2);
  EXPECT_NEAR(p4[1], bad.g, 2);
  EXPECT_NEAR(p7[2], good.r, 2);
  EXPECT_NEAR(p7[1], good.g, 2);
  EXPECT_EQ(p7[2], 0);  // green: exact
}

TEST(EvalRelationsPlot, BadOptionsAndEmptyTrajectoriesAreRefused) {
  testing::TempDir dir;
  RelationsPlotOptions o;
  o.error_high = o.error_low;
  const Trajectory one = testing::make_trajectory("one.txt", {{0.0, 0.0, 0.0, 0.0}});
  EXPECT_THROW(write_relations_plot(one, {}, dir.path() / "a.png", o), std::invalid_argument);
  EXPECT_THROW(
      write_relations_plot(testing::make_trajectory("none.txt", {}), {}, dir.path() / "b.png"),
      std::invalid_argument);
  EXPECT_THROW(write_relations_plot(one, {}, dir.path() / "no-such-dir" / "c.png"),
               std::runtime_error);
}

}  // namespace
}  // namespace sensornet::eval

#include "sensornet/eval/relations.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "eval_test_util.hpp"
#include "sensornet/eval/metrics.hpp"

namespace sensornet::eval {
namespace {

using testing::deg;
using testing::integrate;
using testing::make_trajectory;
using testing::Step;

constexpr double kTight = 1e-9;
constexpr double kRadToDeg = 180.0 / testing::kPi;

Relations parse(const std::string& text) {
  std::istringstream in(text);
  return parse_relations(in, "rel.txt");
}

// The message of the RelationsFileError that parsing `text` throws ("" if none).
std::string error_of(const std::string& text, std::size_t* line = nullptr) {
  try {
    parse(text);
  } catch (const RelationsFileError& e) {
    if (line != nullptr) *line = e.line();
    EXPECT_EQ(e.file(), "rel.txt");
    return e.what();
  }
  return "";
}

Relation rel(double t1, double t2, double x, double y, double yaw) { return {t1, t2, x, y, yaw}; }

Relations make_relations(std::vector<Relation> items) {
  Relations r;
  r.name = "rel.txt";
  r.relations = std::move(items);
  for (std::size_t i = 0; i < r.relations.size(); ++i) r.lines.push_back(i + 1);
  return r;
}

// A curvy path at 0.1 s steps, and relations between its poses (every pose with the next,
// and some long ones) perturbed a little, so that scoring it gives varied non-zero errors.
std::vector<StampedPose> curvy_path() {
  std::vector<Step> steps;
  for (int i = 0; i < 30; ++i) steps.push_back({0.4, 0.05, 0.2 * std::sin(0.4 * i)});
  return integrate(steps);
}

TEST(EvalRelationsFile, ReadsRelationsSkippingCommentsAndBlankLines) {
  const Relations r = parse(
      "# t1 t2 x y z roll pitch yaw\n"
      "\n"
      "976052905.167303 976052911.885496 -0.056990 -0.128430 0.000000 0.000000 0.000000 "
      "-1.682210\n"
      "  \t\n"
      "1.5 2.5 1e-1 -2 0 0 0 3.5  # trailing comment\r\n");
  ASSERT_EQ(r.relations.size(), 2U);
  EXPECT_EQ(r.name, "rel.txt");
  EXPECT_EQ(r.relations[0].t1, 976052905.167303);
  EXPECT_EQ(r.relations[0].t2, 976052911.885496);
  EXPECT_EQ(r.relations[0].x, -0.056990);
  EXPECT_EQ(r.relations[0].y, -0.128430);
  EXPECT_EQ(r.relations[0].yaw, -1.682210);
  EXPECT_EQ(r.relations[1].x, 0.1);
  EXPECT_EQ(r.relations[1].y, -2.0);
  EXPECT_EQ(r.relations[1].yaw, 3.5);
  EXPECT_EQ(r.lines, (std::vector<std::size_t>{3, 5}));
}

TEST(EvalRelationsFile, BadLinesNameTheFileAndLine) {
  const std::string good = "# header\n0 1 1 0 0 0 0 0\n";
  std::size_t line = 0;
  EXPECT_EQ(error_of(good + "1 2 1 0 0 0 0\n", &line),
            "rel.txt:3: expected 8 fields (t1 t2 x y z roll pitch yaw), found 7");
  EXPECT_EQ(line, 3U);
  EXPECT_EQ(error_of(good + "1 2 1 0 0 0 0 0 9\n"),
            "rel.txt:3: expected 8 fields (t1 t2 x y z roll pitch yaw), found 9");
  EXPECT_EQ(error_of(good + "\n1 2 1 zero 0 0 0 0\n", &line),
            "rel.txt:4: field 4 (y) is not a finite number: 'zero'");
  EXPECT_EQ(line, 4U);
  EXPECT_EQ(error_of(good + "1 2 1 0 0 0 0 nan\n"),
            "rel.txt:3: field 8 (yaw) is not a finite number: 'nan'");
  EXPECT_EQ(error_of(good + "inf 2 1 0 0 0 0 0\n"),
            "rel.txt:3: field 1 (t1) is not a finite number: 'inf'");
  EXPECT_EQ(error_of(good + "1 2 1 0 0 0 1e999 0\n"),
            "rel.txt:3: field 7 (pitch) is not a finite number: '1e999'");
  EXPECT_EQ(error_of("# only a comment\n\n", &line), "rel.txt: no relations");
  EXPECT_EQ(line, 0U);
  try {
    read_relations("/nonexistent/sensornet/absent.relations");
    ADD_FAILURE() << "no error";
  } catch (const RelationsFileError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/sensornet/absent.relations: cannot open");
  }
}

TEST(EvalRelations, ExactRelationsOfAHandMadeTrajectoryScoreZero) {
  // Integrated from known steps: along x, a left turn, along y, a left turn, along -x.
  const std::vector<Step> steps{{1, 0, 0},       {1, 0, deg(90)}, {1, 0, 0},
                                {1, 0, deg(90)}, {1, 0, 0},       {1, 0, deg(90)}};
  const Trajectory traj = make_trajectory("traj.txt", integrate(steps, 1.0));
  // p0 (0,0,0) .. p2 (2,0,90°), p4 (2,2,180°), p6 (0,2,270°).
  std::vector<Relation> items;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto t = static_cast<double>(i);
    items.push_back(rel(t, t + 1.0, steps[i].dx, steps[i].dy, steps[i].dtheta));
  }
  items.push_back(rel(0.0, 4.0, 2.0, 2.0, deg(180)));   // p4 seen from the origin
  items.push_back(rel(2.0, 6.0, 2.0, 2.0, deg(180)));   // p6 - p2 = (-2, 2), rotated by -90°
  items.push_back(rel(6.0, 2.0, 2.0, 2.0, deg(-180)));  // the same backwards: inv(E)
  items.push_back(rel(4.0, 4.0, 0.0, 0.0, deg(360)));   // identity, yaw wrapped
  const RelationsEvaluation e = evaluate_relations(traj, make_relations(items));
  EXPECT_EQ(e.used(), items.size());
  EXPECT_EQ(e.skipped, 0U);
  EXPECT_TRUE(e.notice.empty()) << e.notice;
  for (const RelationError& err : e.errors) {
    EXPECT_NEAR(err.trans, 0.0, kTight) << err.relation;
    EXPECT_NEAR(err.rot, 0.0, kTight) << err.relation;
  }
  EXPECT_NEAR(e.trans.max, 0.0, kTight);
  EXPECT_NEAR(e.rot.max, 0.0, kTight);
  EXPECT_NEAR(e.trans.abs_mean, 0.0, kTight);
  EXPECT_NEAR(e.rot.sq_mean, 0.0, kTight);
}

TEST(EvalRelations, AGlobalRigidTransformOfTheTrajectoryChangesNothing) {
  const auto path = curvy_path();
  std::vector<Relation> items;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    for (const std::size_t k : {1U, 7U}) {
      if (i + k >= path.size()) continue;
      const StampedPose& a = path[i];
      const StampedPose& b = path[i + k];
      const double c = std::cos(a.theta);
      const double s = std::sin(a.theta);
      const auto n = static_cast<double>(i);
      items.push_back(rel(a.t, b.t, c * (b.x - a.x) + s * (b.y - a.y) + 0.02 * std::sin(n),
                          -s * (b.x - a.x) + c * (b.y - a.y) - 0.01 * std::cos(n),
                          b.theta - a.theta + 0.03 * std::sin(1.7 * n)));
    }
  }
  const Relations relations = make_relations(items);
  const Trajectory traj = make_trajectory("traj.txt", path);
  Trajectory moved = traj;
  const Rigid2 transform{2.4, -120.0, 35.5};  // a large turn and shift
  for (StampedPose& p : moved.poses) p = transform.apply(p);

  const RelationsEvaluation a = evaluate_relations(traj, relations);
  const RelationsEvaluation b = evaluate_relations(moved, relations);
  ASSERT_EQ(a.used(), items.size());
  ASSERT_EQ(b.used(), items.size());
  EXPECT_GT(a.trans.abs_mean, 0.005);  // the perturbations are seen
  EXPECT_GT(a.rot.abs_mean, 0.5);      // deg
  for (std::size_t i = 0; i < a.errors.size(); ++i) {
    EXPECT_NEAR(a.errors[i].trans, b.errors[i].trans, kTight) << i;
    EXPECT_NEAR(a.errors[i].rot, b.errors[i].rot, kTight) << i;
  }
  EXPECT_NEAR(a.trans.abs_mean, b.trans.abs_mean, kTight);
  EXPECT_NEAR(a.trans.abs_std, b.trans.abs_std, kTight);
  EXPECT_NEAR(a.trans.sq_std, b.trans.sq_std, kTight);
  EXPECT_NEAR(a.rot.abs_mean, b.rot.abs_mean, kTight);
  EXPECT_NEAR(a.rot.sq_std, b.rot.sq_std, kTight);
  EXPECT_NEAR(a.rot.max, b.rot.max, kTight);
}

TEST(EvalRelations, AOneDegreeBendIsSeenExactlyByTheRelationsSpanningIt) {
  // Reference: straight along x, 1 m per 0.1 s. Estimate: the same, but bent by 1° at pose 5
  // (every pose from 5 on turned by 1° about pose 5).
  constexpr std::size_t kBend = 5;
  std::vector<StampedPose> poses;
  for (std::size_t i = 0; i <= 10; ++i) {
    const auto d = static_cast<double>(i);
    const auto after = d - static_cast<double>(kBend);
    poses.push_back(i < kBend ? StampedPose{0.1 * d, d, 0.0, 0.0}
                              : StampedPose{0.1 * d, 5.0 + after * std::cos(deg(1)),
                                            after * std::sin(deg(1)), deg(1)});
  }
  std::vector<Relation> items;
  for (std::size_t i = 0; i <= 10; ++i) {
    for (std::size_t j = i + 1; j <= 10; ++j) {
      items.push_back(rel(poses[i].t, poses[j].t, static_cast<double>(j - i), 0.0, 0.0));
    }
  }
  const RelationsEvaluation e =
      evaluate_relations(make_trajectory("bent.txt", poses), make_relations(items));
  ASSERT_EQ(e.used(), items.size());
  std::size_t spanning = 0;
  for (const RelationError& err : e.errors) {
    const Relation& r = items[err.relation];
    const auto i = static_cast<std::size_t>(std::lround(r.t1 * 10.0));
    const auto j = static_cast<std::size_t>(std::lround(r.t2 * 10.0));
    ASSERT_EQ(err.pose1, i);
    ASSERT_EQ(err.pose2, j);
    if (i < kBend && j >= kBend) {
      ++spanning;
      EXPECT_NEAR(err.rot * kRadToDeg, 1.0, kTight) << i << "-" << j;
      // The part after the bend, (j - 5) m long, swings through 1°: a chord of 2 sin(0.5°).
      EXPECT_NEAR(err.trans, static_cast<double>(j - kBend) * 2.0 * std::sin(deg(0.5)), kTight)
          << i << "-" << j;
    } else {
      EXPECT_NEAR(err.rot, 0.0, kTight) << i << "-" << j;
      EXPECT_NEAR(err.trans, 0.0, kTight) << i << "-" << j;
    }
  }
  EXPECT_EQ(spanning, kBend * 6);  // i in 0..4, j in 5..10
  EXPECT_NEAR(e.rot.max, 1.0, kTight);
  EXPECT_NEAR(e.rot.min, 0.0, kTight);
  const double share = static_cast<double>(spanning) / static_cast<double>(items.size());
  EXPECT_NEAR(e.rot.abs_mean, share, kTight);  // 1° on `spanning` relations, 0 elsewhere
  EXPECT_NEAR(e.rot.sq_mean, share, kTight);
}

TEST(EvalRelations, TranslationalAndRotationalErrorsByHand) {
  // P1 at (1, 1) facing +y, P2 at (1, 3) facing 120°: E = inv(P1)·P2 = (2, 0, 30°), and
  // backwards inv(P2)·P1 = (-sqrt(3), 1, -30°) (P1 - P2 = (0, -2) seen facing 120°).
  const Trajectory traj =
      make_trajectory("traj.txt", {{0.0, 1.0, 1.0, deg(90)}, {1.0, 1.0, 3.0, deg(120)}});
  const RelationsEvaluation e = evaluate_relations(
      traj, make_relations({rel(0.0, 1.0, 2.0, 0.0, deg(30)),     // exact
                            rel(0.0, 1.0, 5.0, 4.0, deg(20)),     // |(2,0) - (5,4)| = 5, 10°
                            rel(0.0, 1.0, 2.0, -0.5, deg(-170)),  // 0.5 m, 200° -> 160°
                            rel(1.0, 0.0, -std::sqrt(3.0), 1.0, deg(-30)),  // backwards, exact
                            rel(1.0, 0.0, -2.0, 0.0, deg(-29))}));
  ASSERT_EQ(e.used(), 5U);
  EXPECT_NEAR(e.errors[0].trans, 0.0, kTight);
  EXPECT_NEAR(e.errors[0].rot, 0.0, kTight);
  EXPECT_NEAR(e.errors[1].trans, 5.0, kTight);
  EXPECT_NEAR(e.errors[1].rot * kRadToDeg, 10.0, kTight);
  EXPECT_NEAR(e.errors[2].trans, 0.5, kTight);
  EXPECT_NEAR(e.errors[2].rot * kRadToDeg, 160.0, kTight);
  EXPECT_NEAR(e.errors[3].trans, 0.0, kTight);
  EXPECT_NEAR(e.errors[3].rot, 0.0, kTight);
  EXPECT_NEAR(e.errors[4].trans, std::hypot(2.0 - std::sqrt(3.0), 1.0), kTight);
  EXPECT_NEAR(e.errors[4].rot * kRadToDeg, 1.0, kTight);
  EXPECT_NEAR(e.trans.max, 5.0, kTight);
  EXPECT_NEAR(e.rot.max, 160.0, kTight);
  EXPECT_NEAR(e.rot.min, 0.0, kTight);
}

TEST(EvalRelations, ARelationWithoutAPoseWithinToleranceIsSkippedAndCounted) {
  const Trajectory traj =
      make_trajectory("traj.txt", {{0.0, 0, 0, 0}, {1.0, 1, 0, 0}, {2.0, 2, 0, 0}, {3.0, 3, 0, 0}});
  const Relations relations =
      make_relations({rel(0.0, 1.0, 1, 0, 0), rel(1.0, 2.05, 1, 0, 0), rel(1.0, 2.25, 1, 0, 0),
                      rel(5.0, 3.0, -2, 0, 0), rel(-0.08, 3.0, 3, 0, 0)});
  const RelationsEvaluation e = evaluate_relations(traj, relations);
  EXPECT_EQ(e.relations, 5U);
  EXPECT_EQ(e.used(), 3U);
  EXPECT_EQ(e.skipped, 2U);
  EXPECT_EQ(e.errors[0].relation, 0U);
  EXPECT_EQ(e.errors[1].relation, 1U);
  EXPECT_EQ(e.errors[2].relation, 4U);
  EXPECT_EQ(e.skipped_detail, "rel.txt:3: no trajectory pose within 0.100 s of t2 2.250000");
  EXPECT_NE(format_report(e).find("relations: 3 used, 2 skipped (tolerance 0.100 s)"),
            std::string::npos)
      << format_report(e);

  const RelationsEvaluation wider = evaluate_relations(traj, relations, {.tolerance = 0.3});
  EXPECT_EQ(wider.used(), 4U);
  EXPECT_EQ(wider.skipped, 1U);
  EXPECT_EQ(wider.skipped_detail, "rel.txt:4: no trajectory pose within 0.300 s of t1 5.000000");
}

TEST(EvalRelations, TakesThePoseNearestInTime) {
  const Trajectory traj =
      make_trajectory("traj.txt", {{0.0, 0, 0, 0}, {1.0, 1, 0, 0}, {2.0, 2, 0, 0}, {3.0, 3, 0, 0}});
  const RelationsEvaluation e =
      evaluate_relations(traj,
                         make_relations({rel(1.04, 2.96, 2, 0, 0), rel(0.96, 1.6, 1, 0, 0),
                                         rel(1.4, 2.5, 1, 0, 0), rel(-0.7, 3.9, 3, 0, 0)}),
                         {.tolerance = 1.0});
  ASSERT_EQ(e.used(), 4U);
  EXPECT_EQ(e.errors[0].pose1, 1U);
  EXPECT_EQ(e.errors[0].pose2, 3U);
  EXPECT_EQ(e.errors[1].pose1, 1U);
  EXPECT_EQ(e.errors[1].pose2, 2U);  // 1.6 is nearer 2 than 1
  EXPECT_EQ(e.errors[2].pose1, 1U);
  EXPECT_EQ(e.errors[2].pose2, 2U);  // 2.5: a tie, the earlier pose
  EXPECT_EQ(e.errors[3].pose1, 0U);  // before the first pose
  EXPECT_EQ(e.errors[3].pose2, 3U);  // after the last
  for (const RelationError& err : e.errors) EXPECT_NEAR(err.trans, 0.0, kTight);
}

TEST(EvalRelations, AnUnsortedTrajectoryIsSortedAndRepeatedStampsKeepTheFirst) {
  // Line 2 goes back in time; 1.0 appears twice (lines 2 and 4), the first at x = 1.
  const Trajectory traj =
      make_trajectory("traj.txt", {{2.0, 2, 0, 0}, {1.0, 1, 0, 0}, {0.0, 0, 0, 0}, {1.0, 7, 7, 1}});
  const RelationsEvaluation e =
      evaluate_relations(traj, make_relations({rel(0.0, 1.0, 1, 0, 0), rel(1.0, 2.0, 1, 0, 0)}));
  ASSERT_EQ(e.used(), 2U);
  EXPECT_EQ(e.errors[0].pose1, 2U);  // indices into the trajectory as given
  EXPECT_EQ(e.errors[0].pose2, 1U);
  EXPECT_EQ(e.errors[1].pose2, 0U);
  EXPECT_NEAR(e.trans.max, 0.0, kTight);
  EXPECT_NEAR(e.rot.max, 0.0, kTight);
  EXPECT_NE(e.notice.find("traj.txt:2: timestamp 1.000000 is earlier than the one before; sorted"),
            std::string::npos)
      << e.notice;
  EXPECT_NE(e.notice.find("traj.txt:4: timestamp 1.000000 repeats (1 repeated in all); kept the "
                          "first"),
            std::string::npos)
      << e.notice;
  EXPECT_NE(format_report(e).find("notice"), std::string::npos);
  EXPECT_EQ(to_json(e)["notice"], e.notice);

  const Trajectory sorted = make_trajectory("traj.txt", {{0.0, 0, 0, 0}, {1.0, 1, 0, 0}});
  EXPECT_TRUE(evaluate_relations(sorted, make_relations({rel(0, 1, 1, 0, 0)})).notice.empty());
}

TEST(EvalRelations, StatisticsAreMeanAndSampleStdOfAbsoluteAndSquaredErrors) {
  const std::vector<double> errors{1.0, 2.0, 3.0, 4.0};
  const ErrorStats s = error_stats(errors);
  EXPECT_DOUBLE_EQ(s.abs_mean, 2.5);
  EXPECT_DOUBLE_EQ(s.abs_std, std::sqrt(5.0 / 3.0));  // (2.25 + 0.25 + 0.25 + 2.25) / (4 - 1)
  EXPECT_DOUBLE_EQ(s.sq_mean, 7.5);                   // (1 + 4 + 9 + 16) / 4
  EXPECT_DOUBLE_EQ(s.sq_std, std::sqrt(43.0));        // (42.25 + 12.25 + 2.25 + 72.25) / (4 - 1)
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);

  const std::vector<double> one{0.5};
  const ErrorStats single = error_stats(one);
  EXPECT_EQ(single.abs_mean, 0.5);
  EXPECT_EQ(single.sq_mean, 0.25);
  EXPECT_EQ(single.abs_std, 0.0);
  EXPECT_EQ(single.sq_std, 0.0);

  // The same set through the metric: relations off by 1..4 m and 1..4 degrees.
  const Trajectory traj = make_trajectory("traj.txt", {{0.0, 0, 0, 0}, {1.0, 1, 0, 0}});
  std::vector<Relation> items;
  for (const double d : errors) items.push_back(rel(0.0, 1.0, 1.0 + d, 0.0, deg(d)));
  const RelationsEvaluation e = evaluate_relations(traj, make_relations(items));
  EXPECT_NEAR(e.trans.abs_mean, 2.5, kTight);
  EXPECT_NEAR(e.trans.abs_std, std::sqrt(5.0 / 3.0), kTight);
  EXPECT_NEAR(e.trans.sq_mean, 7.5, kTight);
  EXPECT_NEAR(e.trans.sq_std, std::sqrt(43.0), kTight);
  EXPECT_NEAR(e.rot.abs_mean, 2.5, kTight);  // degrees
  EXPECT_NEAR(e.rot.abs_std, std::sqrt(5.0 / 3.0), kTight);
  EXPECT_NEAR(e.rot.sq_mean, 7.5, kTight);  // deg^2
  EXPECT_NEAR(e.rot.sq_std, std::sqrt(43.0), kTight);
  EXPECT_NEAR(e.rot.min, 1.0, kTight);
  EXPECT_NEAR(e.rot.max, 4.0, kTight);

  const nlohmann::json j = to_json(e);
  EXPECT_EQ(j["relations"]["used"], 4);
  EXPECT_EQ(j["relations"]["skipped"], 0);
  EXPECT_NEAR(j["translational"]["abs_std_m"].get<double>(), std::sqrt(5.0 / 3.0), kTight);
  EXPECT_NEAR(j["translational"]["sq_mean_m2"].get<double>(), 7.5, kTight);
  EXPECT_NEAR(j["rotational"]["sq_std_deg2"].get<double>(), std::sqrt(43.0), kTight);
  EXPECT_NEAR(j["rotational"]["max_deg"].get<double>(), 4.0, kTight);
}

TEST(EvalRelations, NoUsableRelationIsAnErrorThatHintsAtTimestampDigits) {
  const Trajectory traj = make_trajectory("traj.txt", {{976052900.0, 0, 0, 0}});
  const Relations relations = make_relations({rel(976052905.167303, 976052911.885496, 1, 0, 0)});
  try {
    evaluate_relations(traj, relations);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("traj.txt vs rel.txt: none of the 1 relations has a trajectory pose "
                        "within 0.100 s"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("relations 976052905.167303 .. 976052911.885496 s"), std::string::npos)
        << what;
    EXPECT_NE(what.find("too few digits"), std::string::npos) << what;
  }
  EXPECT_THROW(evaluate_relations(traj, relations, {.tolerance = -1.0}), std::invalid_argument);
  EXPECT_THROW(
      evaluate_relations(traj, relations, {.tolerance = std::numeric_limits<double>::quiet_NaN()}),
      std::invalid_argument);
}

TEST(EvalRelations, IntelRelationsScoreZeroOnTheTreeTheyWereChainedAlong) {
  const auto file = std::filesystem::path(SENSORNET_DATA_DIR) / "benchmark" / "intel.relations";
  ASSERT_TRUE(std::filesystem::exists(file)) << "missing " << file.string();
  const Relations relations = read_relations(file);
  ASSERT_EQ(relations.relations.size(), 2984U);
  std::vector<std::size_t> tree;
  const Trajectory traj = testing::spanning_tree_trajectory(relations, &tree);
  const RelationsEvaluation e = evaluate_relations(traj, relations);
  EXPECT_EQ(e.used(), 2984U);
  EXPECT_EQ(e.skipped, 0U);
  EXPECT_TRUE(e.notice.empty()) << e.notice;
  std::vector<bool> in_tree(relations.relations.size(), false);
  for (const std::size_t r : tree) in_tree[r] = true;
  std::size_t off_tree_with_error = 0;
  for (const RelationError& err : e.errors) {
    if (in_tree[err.relation]) {
      EXPECT_NEAR(err.trans, 0.0, kTight) << relations.lines[err.relation];
      EXPECT_NEAR(err.rot, 0.0, kTight) << relations.lines[err.relation];
    } else if (err.trans > 1e-6) {
      ++off_tree_with_error;  // a loop the reference relations do not close exactly
    }
  }
  // 1 791 timestamps in 4 connected parts of the relations' graph: a tree has 1 787 edges.
  EXPECT_EQ(traj.poses.size(), 1791U);
  EXPECT_EQ(tree.size(), traj.poses.size() - 4);
  EXPECT_GT(off_tree_with_error, 0U);
}

}  // namespace
}  // namespace sensornet::eval

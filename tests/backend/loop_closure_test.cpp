// The back end on a drive once around the rooms-loop building with a heading bias
// (dead reckoning ends metres off): it closes the loop and every pose ends near the truth,
// a forced false closure is flagged and dropped, and two runs give the same bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "loop_world.hpp"
#include "sensornet/backend/submap_backend.hpp"
#include "sensornet/geometry/pose2d.hpp"

namespace sensornet::backend {
namespace {

// -0.01 rad of heading error per metre and 3 % of every (clockwise) turn: -0.23 - 0.19 rad
// over the loop.
constexpr double kBias = -0.008;
constexpr double kTurnError = 0.02;

struct BackendRun {
  std::vector<TimedPose2D> trajectory;
  OccupancyGrid map;
  BackendStats stats;
};

BackendOptions test_options(bool background, bool closures = true, bool matching = false,
                            double node_travel = BackendOptions{}.node_travel,
                            bool motion_edges = false) {
  BackendOptions o;
  o.node_travel = node_travel;
  o.motion_edges = motion_edges;
  // By default the front end's motions alone: no local matching to take the drift out
  // before the loop closes.
  o.local_matching = matching;
  o.background = background;
  if (!closures) o.closure_min_score = o.search_min_score = 1.0;  // nothing is accepted
  return o;
}

// `false_at`: if set, a closure claiming the scan sits at submap 0's origin is forced at
// that scan (metres from the truth).
BackendRun run_backend(const testing::LoopDrive& drive, bool background, std::size_t false_at = 0,
                       bool closures = true, bool matching = false,
                       double node_travel = BackendOptions{}.node_travel,
                       bool motion_edges = false) {
  SubmapBackend backend(test_options(background, closures, matching, node_travel, motion_edges));
  for (std::size_t k = 0; k < drive.scans.size(); ++k) {
    backend.add_scan(drive.scans[k]);
    if (false_at != 0 && k == false_at) backend.add_closure(k, 0, {0.0, 0.0, 0.0});
  }
  backend.finish();
  return {backend.trajectory(), backend.map(), backend.stats()};
}

// Largest position error against the truth (the first pose is the graph's origin).
double max_error(const testing::LoopDrive& drive, const std::vector<Pose2D>& poses) {
  double worst = 0.0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Pose2D truth = geometry::between(drive.truth[0], drive.truth[k]);
    worst = std::max(worst, std::hypot(poses[k].x - truth.x, poses[k].y - truth.y));
  }
  return worst;
}

std::vector<Pose2D> poses_of(const std::vector<TimedPose2D>& t) {
  std::vector<Pose2D> p;
  for (const auto& s : t) p.push_back(s.pose);
  return p;
}

// The largest position error of the back end with options `o` over the drive (inline).
double max_error_with(const testing::LoopDrive& drive, const BackendOptions& o) {
  SubmapBackend backend(o);
  for (const auto& scan : drive.scans) backend.add_scan(scan);
  backend.finish();
  return max_error(drive, poses_of(backend.trajectory()));
}

// Honest bound. The scans are exact, so the search lattice (5 cm, ICP-refined) is not
// what limits; the submaps are. Without local matching each submap is built at the poses
// the biased motions chain, so it is bent inside, and closures move submaps but cannot
// unbend them: over a submap's 6 m of path (with up to one 90 degree turn) the heading
// drifts by up to 0.008 x 6 + 0.02 x pi/2 = 0.08 rad, which at the 3 m from its middle to
// its ends is 0.24 m. Measured: 0.18 m, against 1.25 m without closures.
constexpr double kBound = 0.25;
// With the back end's local matching (the default) the submaps are straight: what is left
// is the ICP residual on exact points, a few millimetres (measured 2.2 mm); 2 cm.
constexpr double kMatchedBound = 0.02;

// The scan where the robot is back at its start, once around the loop.
std::size_t loop_end(const testing::LoopDrive& drive) {
  std::size_t best = drive.truth.size() / 2;
  double best_d = 1e9;
  for (std::size_t k = drive.truth.size() / 2; k < drive.truth.size(); ++k) {
    const double d =
        std::hypot(drive.truth[k].x - drive.truth[0].x, drive.truth[k].y - drive.truth[0].y);
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

TEST(SubmapBackendLoop, DeadReckoningDriftsMetres) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  ASSERT_GT(drive.truth.size(), 250U);
  const std::size_t end = loop_end(drive);
  const Pose2D& dr = drive.dead_reckoning[end];
  EXPECT_GT(std::hypot(dr.x - drive.truth[end].x, dr.y - drive.truth[end].y), 1.0);
}

TEST(SubmapBackendLoop, ClosesTheLoop) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  const BackendRun r = run_backend(drive, true);
  ASSERT_EQ(r.trajectory.size(), drive.truth.size());
  EXPECT_GT(r.stats.closures_accepted, 5U);
  EXPECT_GE(r.stats.submaps, 8U);
  EXPECT_GE(r.stats.optimizations, 2U);
  const double error = max_error(drive, poses_of(r.trajectory));
  RecordProperty("max_error_m", std::to_string(error));
  EXPECT_LT(error, kBound);
  EXPECT_EQ(r.map.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(r.map.resolution, 0.05);
  EXPECT_EQ(r.trajectory[10].stamp, drive.scans[10].stamp);
}

// The closures' variance is widened only where the score is a ridge along the match's
// weakest direction: some of the loop's closures (along its corridors), not all of them
// (rooms pin the pose every way), and the loop still closes.
TEST(SubmapBackendLoop, ClosuresAreWidenedOnlyAlongRidges) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  const BackendRun r = run_backend(drive, false, 0, true, true);
  RecordProperty("closures_widened", std::to_string(r.stats.closures_widened));
  EXPECT_GT(r.stats.closures_widened, 0U);
  EXPECT_LT(r.stats.closures_widened, r.stats.closures_accepted);
  EXPECT_LT(max_error(drive, poses_of(r.trajectory)), kBound);
}

TEST(SubmapBackendLoop, LocalMatchingStraightensTheSubmaps) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  const BackendRun r = run_backend(drive, true, 0, true, true);
  EXPECT_GT(r.stats.local_matches_used, drive.scans.size() * 9 / 10);
  EXPECT_GT(r.stats.closures_accepted, 5U);
  const double error = max_error(drive, poses_of(r.trajectory));
  RecordProperty("max_error_m", std::to_string(error));
  EXPECT_LT(error, kMatchedBound);
}

TEST(SubmapBackendLoop, WithoutClosuresTheDriftStays) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  const BackendRun r = run_backend(drive, true, 0, false);
  EXPECT_EQ(r.stats.closures_accepted, 0U);
  // What the closures have to undo: the drift of the motions, undiminished.
  const double error = max_error(drive, poses_of(r.trajectory));
  RecordProperty("max_error_m", std::to_string(error));
  EXPECT_GT(error, 1.0);
}

TEST(SubmapBackendLoop, ForcedFalseClosureIsRejected) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  // At the far corner of the loop: ~9 m from submap 0's origin.
  const std::size_t at = drive.scans.size() / 2;
  const BackendRun r = run_backend(drive, true, at);
  const BackendRun clean = run_backend(drive, true);
  EXPECT_EQ(clean.stats.closures_outliers, 0U);
  // The forced one, and only it, is flagged and dropped.
  EXPECT_EQ(r.stats.closures_outliers, 1U);
  EXPECT_EQ(r.stats.closures_accepted, clean.stats.closures_accepted + 1);
  const double error = max_error(drive, poses_of(r.trajectory));
  RecordProperty("max_error_m", std::to_string(error));
  EXPECT_LT(error, kBound);
}

// Scans between graph nodes hang on the last node: every scan keeps a pose, the graph is
// smaller, and the loop closes as well as with a node per scan.
TEST(SubmapBackendLoop, ScansBetweenNodesKeepTheirPoses) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  const BackendRun every = run_backend(drive, true, 0, true, true, 0.0);
  const BackendRun sparse = run_backend(drive, true, 0, true, true, 0.35);
  EXPECT_EQ(every.stats.nodes, drive.scans.size());
  ASSERT_EQ(sparse.trajectory.size(), drive.scans.size());
  // 0.1 m + 0.1 rad steps: a node every second or third scan (and at every submap start
  // and closure search).
  EXPECT_LT(sparse.stats.nodes, drive.scans.size() * 2 / 3);
  EXPECT_GT(sparse.stats.closures_accepted, 5U);
  EXPECT_LT(max_error(drive, poses_of(every.trajectory)), kMatchedBound);
  const double error = max_error(drive, poses_of(sparse.trajectory));
  RecordProperty("max_error_m", std::to_string(error));
  EXPECT_LT(error, kMatchedBound);
}

// A forced closure on a scan without a node of its own reaches the graph through that
// scan's offset from its node, and is rejected like one on a node scan: of three
// consecutive scans (0.1 m apart, a node every 0.35 m) at least one has no node.
TEST(SubmapBackendLoop, ForcedFalseClosureOnAScanWithoutNodeIsRejected) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  for (std::size_t at = drive.scans.size() / 2; at < drive.scans.size() / 2 + 3; ++at) {
    const BackendRun r = run_backend(drive, true, at, true, true, 0.35);
    EXPECT_EQ(r.stats.closures_outliers, 1U) << "forced at scan " << at;
    EXPECT_LT(max_error(drive, poses_of(r.trajectory)), kMatchedBound) << "forced at scan " << at;
  }
}

// With the motion edges and the local edges shaped by their ICP the loop closes as well;
// without closures the drift left is the matched chain's, far below the biased motions'.
TEST(SubmapBackendLoop, MotionEdgesKeepTheLoopClosed) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  const double node_travel = BackendOptions{}.node_travel;
  const BackendRun r = run_backend(drive, true, 0, true, true, node_travel, true);
  EXPECT_GT(r.stats.closures_accepted, 5U);
  const double error = max_error(drive, poses_of(r.trajectory));
  RecordProperty("max_error_m", std::to_string(error));
  EXPECT_LT(error, kMatchedBound);
  const BackendRun forced =
      run_backend(drive, true, drive.scans.size() / 2, true, true, node_travel, true);
  EXPECT_EQ(forced.stats.closures_outliers, 1U);
  EXPECT_LT(max_error(drive, poses_of(forced.trajectory)), kMatchedBound);
}

// map() keeps its last rendering and inserts only the scans added since, until a solve
// moves the graph: asked after every scan of the loop (solves in between), it gives the
// same bytes as a rendering of every scan at the graph's poses, and the graph of submaps
// and the path at given poses are what the back end itself reports.
TEST(SubmapBackendLoop, TheKeptMapIsTheWholeRenderingAndTheGraphIsTheBackEnds) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  SubmapBackend backend(test_options(false, true, true));
  auto poses_now = [&] { return backend.graph().poses(); };
  std::size_t compared = 0;
  for (std::size_t k = 0; k < drive.scans.size(); ++k) {
    backend.add_scan(drive.scans[k]);
    const OccupancyGrid kept = backend.map();
    if (k % 50 == 49) {
      ASSERT_EQ(kept, backend.map(poses_now())) << "after scan " << k;
      ++compared;
    }
  }
  backend.finish();
  EXPECT_EQ(backend.map(), backend.map(poses_now()));
  EXPECT_GT(compared, 3U);
  EXPECT_GT(backend.stats().optimizations, 1U);  // the kept map was thrown away on the way
  // The graph's view: submap nodes of the submap kind, the path at the graph's own poses.
  const pose_graph::PoseGraph g = backend.graph();
  ASSERT_EQ(backend.finished_submap_count(), backend.submap_count());  // finish() ends them
  for (std::size_t i = 0; i < backend.submap_count(); ++i) {
    EXPECT_EQ(g.node(backend.submap_node(i)).kind, SubmapBackend::kSubmapNode);
    const OccupancyGrid grid = backend.submap_grid(i);
    EXPECT_GT(grid.width * grid.height, 0U);
  }
  const auto a = backend.trajectory();
  const auto b = backend.trajectory(poses_now());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].pose.x, b[i].pose.x);
  EXPECT_THROW(backend.trajectory({}), std::invalid_argument);
}

// Spins logged at a quarter of the turn (skid steering's slip; FR079's spins are logged
// at 1/2 to 1/10): each 0.3 rad step on the spot is logged as 0.075, 13 deg short. Local
// matching alone (no closures, so nothing else repairs a bent submap): the slip widens the
// headings tried and the correction allowed, and every pose ends within the exact scans'
// few millimetres. Without it (`local_heading_slip: 0`) the corrections are refused as
// beyond local_max_rotation, the logged turns are taken, and the path ends metres off.
TEST(SubmapBackendLoop, SpinsTheOdometryUnderReportsAreMatchedWithinTheSlip) {
  const auto drive = testing::drive_loop(0.0, -0.75, 0.3);
  auto run = [&](double slip) {
    BackendOptions o = test_options(false, false, true);
    o.local_heading_slip = slip;
    return max_error_with(drive, o);
  };
  const double error = run(BackendOptions{}.local_heading_slip);
  const double error_without = run(0.0);
  RecordProperty("max_error_m", std::to_string(error));
  RecordProperty("max_error_without_slip_m", std::to_string(error_without));
  EXPECT_LT(error, kMatchedBound);
  EXPECT_GT(error_without, 1.0);
}

// Scans 0.5 m apart with odometry off by 0.2 m sideways and 0.25 rad at every step, in
// turn to either side (a robot logging every fifth scan on rough wheels; the noisy logs'
// scans are 0.5-3 m apart), within the motion model's 3 sigma (0.29 m / rad here). Local
// matching alone, no closures. ICP from the prediction lands one step in the wrong basin
// and the path ends 0.17 m off; the correlative search over the 3-sigma window gives ICP
// the start that finds it (one switch), and every pose is within the exact scans' mm.
// (Odometry off by more than the model says, 0.3 m sideways, is not what it is for: the
// search then finds a wrong place inside the window, 0.71 m against 0.49 m without it.)
TEST(SubmapBackendLoop, FarApartScansWithRoughOdometryAreFoundByTheLocalSearch) {
  const auto dense = testing::drive_loop(0.0, 0.0);
  testing::LoopDrive drive;
  for (std::size_t k = 0; k < dense.scans.size(); k += 5) {
    FrontEndScan scan = dense.scans[k];
    if (!drive.truth.empty()) {
      Pose2D m = geometry::between(drive.truth.back(), dense.truth[k]);
      const double side = drive.scans.size() % 2 == 0 ? 1.0 : -1.0;
      m.y += 0.2 * side;
      m.theta += 0.25 * side;
      scan.motion = m;
    }
    drive.truth.push_back(dense.truth[k]);
    drive.scans.push_back(std::move(scan));
  }
  auto run = [&](bool search) {
    BackendOptions o = test_options(false, false, true);
    o.local_search = search;
    return max_error_with(drive, o);
  };
  const double error = run(true);
  const double error_without = run(false);
  RecordProperty("max_error_m", std::to_string(error));
  RecordProperty("max_error_without_search_m", std::to_string(error_without));
  EXPECT_LT(error, kMatchedBound);
  EXPECT_GT(error_without, 0.1);
}

// live_map(), asked after every scan as a running node would: a solve's re-rendering waits
// for a tenth more scans, so it renders from scratch far less often than map() asked as
// often (which renders again after every solve), and the final map is the same bytes.
TEST(SubmapBackendLoop, TheLiveMapRendersASolveAgainOnlyAfterATenthMoreScans) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  auto run = [&](bool live) {
    SubmapBackend backend(test_options(false, true, true));
    for (const auto& scan : drive.scans) {
      backend.add_scan(scan);
      (void)(live ? backend.live_map() : backend.map());
    }
    const BackendStats before_finish = backend.stats();
    backend.finish();
    const OccupancyGrid final_map = backend.map();
    EXPECT_EQ(final_map, backend.map(backend.graph().poses()));
    return std::make_pair(before_finish, final_map);
  };
  const auto [live, live_final] = run(true);
  const auto [exact, exact_final] = run(false);
  RecordProperty("renders_live", std::to_string(live.map_renders));
  RecordProperty("renders_exact", std::to_string(exact.map_renders));
  // Measured: 4 solves; 5 renderings from scratch for map(), 3 for live_map() (the first,
  // the solves' that came after a tenth more scans, the blocks' growth).
  ASSERT_GE(exact.optimizations, 3U);
  EXPECT_GE(exact.map_renders, exact.optimizations);
  EXPECT_LT(live.map_renders, exact.map_renders);
  EXPECT_EQ(live_final, exact_final);
}

TEST(SubmapBackendLoop, RunsAreBitIdentical) {
  const auto drive = testing::drive_loop(kBias, kTurnError);
  const BackendRun a = run_backend(drive, true);
  const BackendRun b = run_backend(drive, true);
  const BackendRun inline_run = run_backend(drive, false);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  ASSERT_EQ(a.trajectory.size(), inline_run.trajectory.size());
  const std::size_t bytes = a.trajectory.size() * sizeof(TimedPose2D);
  EXPECT_EQ(std::memcmp(a.trajectory.data(), b.trajectory.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(a.trajectory.data(), inline_run.trajectory.data(), bytes), 0);
  EXPECT_EQ(a.map, b.map);
  EXPECT_EQ(a.map, inline_run.map);
  EXPECT_EQ(a.stats.closures_accepted, inline_run.stats.closures_accepted);
}

}  // namespace
}  // namespace sensornet::backend

// fusion_server live over DDS, on mixed vendors: the simulated robot drives the start of
// the Intel lab's path, robot_node maps it, two sensor_nodes with simulated URG-04LX
// stand near that path, and fusion_server locks both sensors at their true poses,
// publishes a global map covering them, writes its files and state, and a second
// fusion_server resumes the locks from that state with no robot map at all.
//
// The robot's map frame is the world frame: the simulated robot's odometry starts at the
// path's first pose and robot_node's SLAM starts there, so the estimates are compared with the
// sensors' true poses directly (and the robot's first path pose is checked to be that
// pose).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>

#include "sensornet/dds/participant.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"
#include "sensornet/testing/child_process.hpp"
#include "sensornet/testing/test_domain.hpp"
#include "vendor_param.hpp"

namespace sensornet {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
const std::string kIntel = SENSORNET_DATA_DIR "/carmen/intel-corrected.log.gz";
constexpr double kDeg = M_PI / 180.0;

struct TrueSensor {
  std::string id;
  Pose2D pose;  // world_T_sensor, as configured in its sim source
};

// Two log poses (free space the robot really stood in) with walls all round: s1 in the
// first corridor facing its closed end, s2 at the junction with the curved corridor.
// The first 26 poses of the log's path pass within 0.1 m of both.
const std::vector<TrueSensor> kSensors = {{"s1", {1.7, 0.0, 2.8}}, {"s2", {9.0, -0.7, -0.8}}};
constexpr std::size_t kPathPoses = 26;

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

std::string dds_line(const std::string& vendor, uint32_t domain) {
  return "dds: {vendor: " + vendor + ", domain: " + std::to_string(domain) + ", loopback: true}\n";
}

std::map<std::string, uint64_t> counters_of(const NodeStatus& s) {
  std::map<std::string, uint64_t> c;
  for (const auto& kv : s.counters) c[kv.name] = kv.value;
  return c;
}

class FusionServerLive : public ::testing::TestWithParam<dds::Vendor> {
 protected:
  void SetUp() override {
    fusion_vendor_ = std::string(dds::to_string(GetParam()));
    other_vendor_ = std::string(dds::to_string(dds::other(GetParam())));
    dir_ = std::filesystem::temp_directory_path() /
           ("sensornet-fusion-live-" + std::to_string(domain_.id()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    // The test reads on the other vendor.
    participant_.emplace(testing::loopback_options(dds::other(GetParam()), domain_.id()));
  }

  std::string fusion_config(const std::string& name = "fusion.yaml") {
    const auto path = dir_ / name;
    // Debug: each registration try and why it was rejected (its stderr is the test's), so
    // that a sensor left searching says why (a CI run once saw s1 stay searching).
    std::ofstream(path) << "log_level: debug\n"
                        << "server: {robot_id: robot, save_period_s: 5.0}\n"
                        << dds_line(fusion_vendor_, domain_.id());
    return path.string();
  }

  std::vector<std::string> fusion_argv(const std::string& state, const std::string& out) {
    return {
        SENSORNET_FUSION_SERVER, "--config", fusion_config(), "--state-dir", state, "--out", out};
  }

  testing::DomainLease domain_;
  std::string fusion_vendor_, other_vendor_;
  std::filesystem::path dir_;
  std::optional<dds::Participant> participant_;
};

TEST_P(FusionServerLive, LocksSensorsAtTheirTruePosesAndResumesFromItsState) {
  // The robot: the first poses of the log's path as waypoints (the robot starts at the
  // first, facing the second).
  const double test_start = Time::now().seconds();
  auto path = robot_sim::load_carmen_trajectory(kIntel);
  ASSERT_GT(path.size(), kPathPoses);
  path.resize(kPathPoses);
  {
    std::ofstream sim(dir_ / "sim.yaml");
    sim << "robot_id: robot\nlog_level: warn\nworld: {carmen: " << kIntel << "}\n"
        << "path:\n  waypoints: [";
    for (std::size_t i = 0; i < path.size(); ++i)
      sim << (i ? ", [" : "[") << path[i].pose.x << ", " << path[i].pose.y << "]";
    sim << "]\n  speed: 0.5\nlidar: {scan_every: 4}\nrealtime: true\nrealtime_factor: 4.0\n"
        << "wait_for_reader: 30\nprogress_interval: 0\n"
        << dds_line(other_vendor_, domain_.id());
  }
  std::ofstream(dir_ / "robot.yaml") << "log_level: warn\nslam: {particles: 10}\n"
                                     << dds_line(other_vendor_, domain_.id());
  for (const TrueSensor& s : kSensors) {
    std::ofstream(dir_ / (s.id + ".yaml"))
        << "node_id: " << s.id << "\nlog_level: warn\n"
        << dds_line(other_vendor_, domain_.id()) << "source:\n  type: sim\n  sim:\n"
        << "    world: {carmen: " << kIntel << "}\n"
        << "    pose: [" << s.pose.x << ", " << s.pose.y << ", " << s.pose.theta << "]\n"
        << "    seed: " << (s.id == "s1" ? 11 : 12) << "\n    realtime: true\n";
  }
  const std::string state = (dir_ / "state").string();
  const std::string out = (dir_ / "out").string();

  auto estimates = participant_->create_reader(topics::kSensorPose);
  auto global_maps = participant_->create_reader(topics::kGlobalMap);
  auto trajectories = participant_->create_reader(topics::kRobotTrajectory);
  auto status = participant_->create_reader(topics::kStatus);

  auto fusion = std::make_unique<testing::ChildProcess>(fusion_argv(state, out));
  std::vector<std::unique_ptr<testing::ChildProcess>> sensors;
  for (const TrueSensor& s : kSensors) {
    sensors.push_back(std::make_unique<testing::ChildProcess>(std::vector<std::string>{
        SENSORNET_SENSOR_NODE, "--config", (dir_ / (s.id + ".yaml")).string()}));
  }
  auto robot = std::make_unique<testing::ChildProcess>(
      std::vector<std::string>{SENSORNET_ROBOT_NODE, "--config", (dir_ / "robot.yaml").string()});
  testing::ChildProcess sim({SENSORNET_SIM_ROBOT, "--config", (dir_ / "sim.yaml").string()});

  // Wait until both sensors are locked (samples, not time: the deadline only bounds a
  // failure).
  std::map<std::string, SensorPoseEstimate> latest;
  std::optional<Trajectory> first_path;
  auto all_locked = [&] {
    for (const TrueSensor& s : kSensors) {
      const auto it = latest.find(s.id);
      if (it == latest.end() || it->second.state != RegistrationState::kLocked) return false;
    }
    return true;
  };
  const auto lock_deadline = Clock::now() + 150s;
  while (!all_locked() && Clock::now() < lock_deadline) {
    estimates.wait(200ms);
    for (auto& e : estimates.take()) {
      std::printf("estimate %s: %s (%.3f, %.3f, %.2f deg)\n", e.data.sensor_id.c_str(),
                  std::string(to_string(e.data.state)).c_str(), e.data.pose.pose.x,
                  e.data.pose.pose.y, e.data.pose.pose.theta / kDeg);
      latest[e.data.sensor_id] = e.data;
    }
    for (auto& t : trajectories.take())
      if (!first_path && !t.data.poses.empty()) first_path = std::move(t.data);
  }
  ASSERT_TRUE(all_locked()) << "not every sensor locked; fusion_server's log above has the "
                               "last rejection reason of each";

  // The robot's map frame is the world: its path starts at the path's first pose.
  for (auto& t : trajectories.take())
    if (!first_path && !t.data.poses.empty()) first_path = std::move(t.data);
  ASSERT_TRUE(first_path.has_value());
  const Pose2D start = first_path->poses.front().pose;
  const double start_heading =
      std::atan2(path[1].pose.y - path[0].pose.y, path[1].pose.x - path[0].pose.x);
  std::printf(
      "robot path starts at (%.3f, %.3f, %.2f deg); first waypoint (%.3f, %.3f, %.2f deg)\n",
      start.x, start.y, start.theta / kDeg, path[0].pose.x, path[0].pose.y, start_heading / kDeg);
  EXPECT_LT(std::hypot(start.x - path[0].pose.x, start.y - path[0].pose.y), 0.05);
  EXPECT_LT(std::abs(wrap(start.theta - start_heading)), 2.0 * kDeg);

  for (const TrueSensor& s : kSensors) {
    const Pose2D e = latest.at(s.id).pose.pose;
    const double d = std::hypot(e.x - s.pose.x, e.y - s.pose.y);
    const double dt = std::abs(wrap(e.theta - s.pose.theta));
    std::printf(
        "%s: estimate (%.3f, %.3f, %.2f deg), truth (%.3f, %.3f, %.2f deg): error %.1f mm, "
        "%.2f deg; score %.2f overlap %.2f\n",
        s.id.c_str(), e.x, e.y, e.theta / kDeg, s.pose.x, s.pose.y, s.pose.theta / kDeg, 1e3 * d,
        dt / kDeg, latest.at(s.id).fit_score, latest.at(s.id).overlap);
    EXPECT_LT(d, 0.1) << s.id;
    EXPECT_LT(dt, 2.0 * kDeg) << s.id;
    EXPECT_GE(latest.at(s.id).header.stamp.seconds(), test_start - 1.0)
        << s.id << ": estimates carry wall-clock stamps";
  }

  // A global map made after both locks (stamped no earlier than the last of them)
  // covers both sensors: known and free around each.
  double locked_stamp = 0.0;
  for (const TrueSensor& s : kSensors)
    locked_stamp = std::max(locked_stamp, latest.at(s.id).header.stamp.seconds());
  std::optional<OccupancyGrid> global;
  const auto map_deadline = Clock::now() + 60s;
  auto map_covers = [&](const OccupancyGrid& g) {
    if (g.header.stamp.seconds() < locked_stamp) return false;
    for (const TrueSensor& s : kSensors) {
      const double gx = (s.pose.x - g.origin.x) / g.resolution;
      const double gy = (s.pose.y - g.origin.y) / g.resolution;
      if (gx < 0 || gy < 0 || gx >= g.width || gy >= g.height) return false;
    }
    return true;
  };
  while (Clock::now() < map_deadline && !(global && map_covers(*global))) {
    global_maps.wait(200ms);
    for (auto& m : global_maps.take()) global = std::move(m.data);
  }
  ASSERT_TRUE(global.has_value()) << "no global map";
  std::printf("global map %ux%u at %.3f m, origin (%.2f, %.2f)\n", global->width, global->height,
              global->resolution, global->origin.x, global->origin.y);
  ASSERT_TRUE(map_covers(*global));
  EXPECT_DOUBLE_EQ(global->origin.theta, 0.0);
  for (const TrueSensor& s : kSensors) {
    std::size_t cells = 0, known = 0, free = 0;
    const int r = static_cast<int>(std::lround(0.5 / global->resolution));
    const long cx =
        static_cast<long>(std::floor((s.pose.x - global->origin.x) / global->resolution));
    const long cy =
        static_cast<long>(std::floor((s.pose.y - global->origin.y) / global->resolution));
    for (long y = cy - r; y <= cy + r; ++y) {
      for (long x = cx - r; x <= cx + r; ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r) continue;
        if (x < 0 || y < 0 || x >= long{global->width} || y >= long{global->height}) continue;
        ++cells;
        const int8_t v = global->data[std::size_t(y) * global->width + std::size_t(x)];
        known += v >= 0;
        free += v >= 0 && v < 50;
      }
    }
    std::printf("%s: %zu cells within 0.5 m, %zu known, %zu free\n", s.id.c_str(), cells, known,
                free);
    EXPECT_GE(known, cells * 9 / 10) << s.id;
    EXPECT_GE(free, known * 9 / 10) << s.id;
  }

  // Its status agrees, and nothing the real nodes sent was rejected.
  std::optional<NodeStatus> server_status;
  const auto status_deadline = Clock::now() + 30s;
  while (Clock::now() < status_deadline &&
         !(server_status && counters_of(*server_status)["locked"] == kSensors.size())) {
    status.wait(200ms);
    for (auto& s : status.take())
      if (s.data.node_id == "fusion_server") server_status = std::move(s.data);
  }
  ASSERT_TRUE(server_status.has_value());
  {
    auto c = counters_of(*server_status);
    EXPECT_EQ(c["locked"], kSensors.size());
    EXPECT_EQ(c["sensors"], kSensors.size());
    EXPECT_GE(c["robot_maps"], 1U);
    EXPECT_EQ(c["rejected_inputs"], 0U) << server_status->last_error;
    EXPECT_EQ(server_status->vendor, fusion_vendor_);
    std::printf("fusion_server status: %llu registrations, %llu robot maps, %llu global maps\n",
                static_cast<unsigned long long>(c["registrations"]),
                static_cast<unsigned long long>(c["robot_maps"]),
                static_cast<unsigned long long>(c["global_maps"]));
  }

  // Stopped, the server writes its files and state, and exits 0.
  fusion->terminate();
  EXPECT_EQ(fusion->wait(), 0);
  for (const auto& f :
       {std::filesystem::path(out) / "global.pgm", std::filesystem::path(out) / "global.yaml",
        std::filesystem::path(out) / "global.png", std::filesystem::path(state) / "state.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(f)) << f;
    if (std::filesystem::exists(f)) {
      EXPECT_GT(std::filesystem::file_size(f), 0U) << f;
    }
  }
  // Its last estimates (it waited for our acknowledgements before exiting).
  for (auto& e : estimates.take()) latest[e.data.sensor_id] = e.data;
  (void)status.take();

  // Without any robot map (robot_node stopped), a second server resumes the locks.
  robot->terminate();
  EXPECT_EQ(robot->wait(), 0);
  sim.terminate();  // done driving by now, or stopped
  EXPECT_EQ(sim.wait(), 0);
  testing::ChildProcess resumed(fusion_argv(state, (dir_ / "out2").string()));
  std::map<std::string, SensorPoseEstimate> again;
  std::optional<NodeStatus> resumed_status;
  const auto resume_deadline = Clock::now() + 60s;
  auto resumed_all = [&] {
    return again.size() == kSensors.size() && resumed_status &&
           counters_of(*resumed_status)["locked"] == kSensors.size();
  };
  while (!resumed_all() && Clock::now() < resume_deadline) {
    estimates.wait(200ms);
    for (auto& e : estimates.take()) again[e.data.sensor_id] = e.data;
    for (auto& s : status.take())
      if (s.data.node_id == "fusion_server") resumed_status = std::move(s.data);
  }
  ASSERT_TRUE(resumed_all()) << again.size() << " estimates";
  const auto c = counters_of(*resumed_status);
  EXPECT_EQ(c.at("robot_maps"), 0U) << "resumed from the state, not registered again";
  EXPECT_EQ(c.at("registrations"), 0U);
  for (const TrueSensor& s : kSensors) {
    const SensorPoseEstimate& a = latest.at(s.id);
    const SensorPoseEstimate& b = again.at(s.id);
    EXPECT_EQ(b.state, RegistrationState::kLocked) << s.id;
    EXPECT_NEAR(b.pose.pose.x, a.pose.pose.x, 1e-9) << s.id;
    EXPECT_NEAR(b.pose.pose.y, a.pose.pose.y, 1e-9) << s.id;
    EXPECT_NEAR(b.pose.pose.theta, a.pose.pose.theta, 1e-9) << s.id;
    EXPECT_NEAR(b.fit_score, a.fit_score, 1e-9) << s.id;
  }
  resumed.terminate();
  EXPECT_EQ(resumed.wait(), 0);
  for (auto& s : sensors) {
    s->terminate();
    EXPECT_EQ(s->wait(), 0);
  }
}

TEST_P(FusionServerLive, SurvivesMalformedInputsAndCountsThem) {
  auto status = participant_->create_reader(topics::kStatus);
  auto maps = participant_->create_writer(topics::kSensorMap);
  auto scans = participant_->create_writer(topics::kSensorScan);
  testing::ChildProcess fusion(
      {SENSORNET_FUSION_SERVER, "--config", fusion_config(), "--log-level", "warn"});

  std::optional<NodeStatus> last;
  // Waits for a fusion_server status satisfying pred; `each` runs between waits (to
  // repeat best-effort samples until they are answered).
  auto await = [&](
                   const std::function<bool(const NodeStatus&)>& pred,
                   const std::function<void()>& each = [] {}) {
    const auto deadline = Clock::now() + 60s;
    while (Clock::now() < deadline) {
      each();
      status.wait(200ms);
      for (auto& s : status.take()) {
        if (s.data.node_id != "fusion_server") continue;
        last = std::move(s.data);
        if (pred(*last)) return true;
      }
    }
    return false;
  };
  ASSERT_TRUE(await([](const NodeStatus&) { return true; })) << "no status from fusion_server";
  EXPECT_EQ(counters_of(*last).at("rejected_inputs"), 0U);

  // A map whose data does not fill width x height (reliable and latched: sent once).
  OccupancyGrid bad_map;
  bad_map.map_id = "bad-map";
  bad_map.resolution = 0.05;
  bad_map.width = 100;
  bad_map.height = 100;
  bad_map.data.assign(5000, 0);
  maps.write(bad_map);
  ASSERT_TRUE(await([](const NodeStatus& s) { return counters_of(s).at("rejected_inputs") >= 1; }))
      << "the malformed map was not counted";
  const uint64_t after_map = counters_of(*last).at("rejected_inputs");
  EXPECT_NE(last->last_error.find("local map from 'bad-map'"), std::string::npos)
      << last->last_error;
  EXPECT_EQ(last->health, HealthLevel::kWarn);

  // A scan with NaN ranges (best effort: repeated until counted).
  LaserScan bad_scan;
  bad_scan.sensor_id = "bad-scan";
  bad_scan.angle_min = -2.0F;
  bad_scan.angle_increment = 0.01F;
  bad_scan.range_max = 5.6F;
  bad_scan.ranges.assign(400, 2.0F);
  for (std::size_t i = 0; i < bad_scan.ranges.size(); i += 3)
    bad_scan.ranges[i] = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(
      await([&](const NodeStatus& s) { return counters_of(s).at("rejected_inputs") > after_map; },
            [&] { scans.write(bad_scan); }))
      << "the NaN scan was not counted";
  EXPECT_NE(last->last_error.find("scan from 'bad-scan'"), std::string::npos) << last->last_error;
  // Neither became a sensor; a good scan still does (the node is alive and reading).
  EXPECT_EQ(counters_of(*last).at("sensors"), 0U);
  LaserScan good = bad_scan;
  good.sensor_id = "good-scan";
  good.ranges.assign(400, 2.0F);
  ASSERT_TRUE(await([](const NodeStatus& s) { return counters_of(s).at("sensors") == 1; },
                    [&] { scans.write(good); }))
      << "a good scan after the bad ones was not taken";
  std::printf("rejected_inputs %llu, last error: %s\n",
              static_cast<unsigned long long>(counters_of(*last).at("rejected_inputs")),
              last->last_error.c_str());
  fusion.terminate();
  EXPECT_EQ(fusion.wait(), 0);
}

INSTANTIATE_TEST_SUITE_P(Vendors, FusionServerLive, testing::all_vendors(), testing::vendor_name);

}  // namespace
}  // namespace sensornet

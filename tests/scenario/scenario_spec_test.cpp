// Scenario files: the committed scenarios load, validate and place their sensors sensibly;
// errors name the key or the sensor; the rooms-loop world is what the generator produces.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <numbers>
#include <string>

#include <unistd.h>

#include "sensornet/mapping/map_io.hpp"
#include "sensornet/scenario/scenario_spec.hpp"
#include "sensornet/sim/simulated_lidar.hpp"
#include "sensornet/worlds/rooms_loop_world.hpp"

namespace sensornet::scenario {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
const fs::path kDir = SENSORNET_SCENARIO_DIR;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A scenario on the committed rooms-loop world with the given sensors block.
std::string rooms_with(const std::string& sensors, const std::string& extra = "") {
  return "world: {yaml: " + (kDir / "worlds/rooms-loop.yaml").string() +
         "}\nrobot: {waypoints: [[0.8, -1.6], [0.8, -0.4]]}\nsensors:\n" + sensors + extra;
}

ScenarioSpec parse(const std::string& yaml) { return parse_scenario(yaml, "test.yaml", "/base"); }

// Distance from p to the segment a-b.
double to_segment(const Point2D& p, const Point2D& a, const Point2D& b) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  const double t =
      len2 > 0.0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

// Where a person would mount a sensor: at least 0.1 m of free space all round, and a
// scan that sees plenty of structure (at least 200 of the URG-04LX's 683 beams return).
void expect_good_placement(const ScenarioSpec& spec, std::shared_ptr<const sim::World> world) {
  sim::SimulatedLidar lidar(world, device_model("urg04lx"), 1, {"check", "laser", false});
  for (const auto& s : spec.sensors) {
    double nearest = sim::kNoHit;
    for (int k = 0; k < 360; ++k) {
      nearest = std::min(nearest, world->cast(s.pose.x, s.pose.y, k * kPi / 180.0, 0.5));
    }
    EXPECT_GE(nearest, 0.1) << s.id << ": a wall within 0.1 m";
    const auto scan = lidar.scan_at(s.pose, Time{});
    const auto returns = std::count_if(scan.ranges.begin(), scan.ranges.end(),
                                       [](float r) { return std::isfinite(r) && r > 0.0F; });
    EXPECT_GE(returns, 200) << s.id << ": only " << returns << " of 683 beams return";
  }
}

TEST(ScenarioSpec, RoomsLoopLoadsAndValidates) {
  const auto spec = load_scenario(kDir / "rooms-loop.yaml");
  EXPECT_EQ(spec.name, "rooms-loop");
  EXPECT_EQ(spec.world.kind, WorldSpec::Kind::kMapFile);
  EXPECT_TRUE(fs::exists(spec.world.yaml)) << spec.world.yaml;
  EXPECT_TRUE(spec.robot.trajectory.empty());
  EXPECT_GE(spec.robot.waypoints.size(), 6U);
  EXPECT_EQ(spec.robot.lidar, "utm30lx");
  ASSERT_EQ(spec.sensors.size(), 4U);
  const RunSpec defaults;
  EXPECT_EQ(spec.run.sensor_scan_period_s, defaults.sensor_scan_period_s);
  EXPECT_EQ(spec.run.registration_period_s, defaults.registration_period_s);
  EXPECT_EQ(spec.run.robot_particles, defaults.robot_particles);

  // Near the published positions, guesses off like the published table.
  const Point2D published[] = {{0.0, -0.5}, {8.1, 0.5}, {8.1, -6.4}, {0.0, -5.9}};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& s = spec.sensors[i];
    EXPECT_EQ(s.model, "urg04lx");
    EXPECT_LT(std::hypot(s.pose.x - published[i].x, s.pose.y - published[i].y), 0.3) << s.id;
    ASSERT_TRUE(s.guess.has_value()) << s.id;
    const double off = std::hypot(s.guess->x - s.pose.x, s.guess->y - s.pose.y);
    EXPECT_GE(off, 0.069) << s.id;
    EXPECT_LE(off, 0.52) << s.id;
    EXPECT_LE(std::abs(s.guess->theta - s.pose.theta), 10.0 * kPi / 180.0 + 1e-9) << s.id;
  }

  const auto world = build_world(spec);
  EXPECT_NO_THROW(validate_scenario(spec, *world));
  expect_good_placement(spec, world);
  // The robot drives the loop and comes back: it passes each sensor's room within 3 m,
  // and its last leg revisits the first one.
  const auto& w = spec.robot.waypoints;
  for (const auto& s : spec.sensors) {
    double d = 1e9;
    for (std::size_t k = 1; k < w.size(); ++k) {
      d = std::min(d, to_segment({s.pose.x, s.pose.y}, w[k - 1], w[k]));
    }
    EXPECT_LE(d, 3.0) << s.id;
  }
  EXPECT_LT(to_segment(w[1], w[w.size() - 2], w.back()), 1e-9) << "the end revisits the start";

  const auto robot = robot_options(spec, world);
  EXPECT_EQ(robot.waypoints, spec.robot.waypoints);
  EXPECT_EQ(robot.lidar.name, "UTM-30LX");
  EXPECT_NO_THROW(robot.validate());
}

TEST(ScenarioSpec, Intel20LoadsAndValidates) {
  const auto spec = load_scenario(kDir / "intel-20.yaml");
  EXPECT_EQ(spec.world.kind, WorldSpec::Kind::kCarmen);
  EXPECT_EQ(spec.world.carmen.filename(), "intel-corrected.log.gz");
  ASSERT_TRUE(fs::exists(spec.world.carmen)) << spec.world.carmen;
  EXPECT_EQ(spec.robot.trajectory, spec.world.carmen);
  ASSERT_EQ(spec.sensors.size(), 20U);
  for (const auto& s : spec.sensors) EXPECT_FALSE(s.guess.has_value()) << s.id;

  const auto world = build_world(spec);
  EXPECT_NO_THROW(validate_scenario(spec, *world));
  expect_good_placement(spec, world);

  // Spread over the building, and the reference trajectory passes within 3 m of each.
  const auto robot = robot_options(spec, world);
  ASSERT_GE(robot.trajectory.size(), 100U);
  for (std::size_t i = 0; i < spec.sensors.size(); ++i) {
    const auto& s = spec.sensors[i];
    for (std::size_t j = 0; j < i; ++j) {
      const auto& o = spec.sensors[j];
      EXPECT_GE(std::hypot(s.pose.x - o.pose.x, s.pose.y - o.pose.y), 3.5) << s.id << " " << o.id;
    }
    double d = 1e9;
    for (std::size_t k = 1; k < robot.trajectory.size(); ++k) {
      const auto& a = robot.trajectory[k - 1].pose;
      const auto& b = robot.trajectory[k].pose;
      d = std::min(d, to_segment({s.pose.x, s.pose.y}, {a.x, a.y}, {b.x, b.y}));
    }
    EXPECT_LE(d, 3.0) << s.id;
  }
}

TEST(ScenarioSpec, RoomsLoopWorldRegeneratesByteIdentically) {
  const fs::path out = fs::temp_directory_path() / ("scenario_rooms_" + std::to_string(::getpid()));
  fs::create_directories(out);
  mapping::save_map(worlds::rooms_loop_grid(), out / "rooms-loop.yaml");
  const auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  };
  for (const char* name : {"rooms-loop.yaml", "rooms-loop.pgm"}) {
    const auto fresh = bytes(out / name);
    EXPECT_FALSE(fresh.empty()) << name;
    EXPECT_TRUE(fresh == bytes(kDir / "worlds" / name))
        << name << " differs from the generator: run sensornet-world --rooms-loop --out "
        << "deploy/scenarios/worlds --name rooms-loop";
  }
  fs::remove_all(out);
  // What it is: 10 m x 9 m of 5 cm cells, walls, free space and unknown.
  const auto grid = worlds::rooms_loop_grid();
  EXPECT_EQ(grid.width, 200U);
  EXPECT_EQ(grid.height, 180U);
  const sim::World world(grid);
  EXPECT_TRUE(world.occupied(-0.4, 0.0));   // west outer wall
  EXPECT_FALSE(world.occupied(0.8, -3.0));  // west doorway
  EXPECT_TRUE(world.occupied(0.0, -3.0));   // west partition
  EXPECT_TRUE(world.unknown(4.0, -3.0));    // inside the central block
}

TEST(ScenarioSpec, AMirroredWorldIsTheWorldBesideItsMirrorImage) {
  const std::string sensor = "  - {id: s0, pose: [1, -0.5, 0]}\n";
  const OccupancyGrid plain = world_grid(parse(rooms_with(sensor)));
  std::string mirrored_yaml = rooms_with(sensor);
  mirrored_yaml.replace(mirrored_yaml.find("}\nrobot"), 1, ", mirror: true}");
  const ScenarioSpec spec = parse(mirrored_yaml);
  EXPECT_TRUE(spec.world.mirror);
  const OccupancyGrid m = world_grid(spec);
  ASSERT_EQ(m.width, 2 * plain.width);
  ASSERT_EQ(m.height, plain.height);
  EXPECT_EQ(m.origin, plain.origin);  // the original keeps its coordinates
  for (uint32_t y = 0; y < plain.height; ++y) {
    for (uint32_t x = 0; x < plain.width; ++x) {
      const int8_t v = plain.data[y * plain.width + x];
      ASSERT_EQ(m.data[y * m.width + x], v);
      ASSERT_EQ(m.data[y * m.width + m.width - 1 - x], v);
    }
  }
  // Still a valid scenario: the sensors and the path are checked against the whole world.
  EXPECT_NO_THROW(validate_scenario(spec, sim::World(m)));
}

TEST(ScenarioSpec, UnknownKeysAreErrorsNamingTheKey) {
  const std::string ok = "  - {id: s0, pose: [1, -0.5, 0]}\n";
  EXPECT_NO_THROW(parse(rooms_with(ok)));
  auto m = message_of([&] { parse(rooms_with(ok, "colour: red\n")); });
  EXPECT_TRUE(contains(m, "test.yaml: unknown key colour")) << m;
  m = message_of([&] { parse(rooms_with(ok, "run: {sensor_scan_period: 1}\n")); });
  EXPECT_TRUE(contains(m, "run.sensor_scan_period")) << m;
  m = message_of([&] {
    parse("world: {yaml: w.yaml}\nrobot: {waypoints: [[0, 0], [1, 0]], sped: 1}\nsensors:\n" + ok);
  });
  EXPECT_TRUE(contains(m, "robot.sped")) << m;
  m = message_of([&] { parse(rooms_with(ok + "  - {id: s1, pose: [1, -1, 0], colour: red}\n")); });
  EXPECT_TRUE(contains(m, "sensors[1].colour")) << m;
  EXPECT_TRUE(contains(m, "'s1'")) << m;
}

TEST(ScenarioSpec, ImpossiblePosesAreErrorsNamingTheSensor) {
  const auto spec_wall =
      parse(rooms_with("  - {id: s0, pose: [1, -0.5, 0]}\n"
                       "  - {id: in-wall, pose: [-0.4, 0.0, 0]}\n"));
  const auto world = build_world(spec_wall);
  auto m = message_of([&] { validate_sensor_poses(spec_wall, *world); });
  EXPECT_TRUE(contains(m, "test.yaml: sensor 'in-wall' (sensors[1])")) << m;
  EXPECT_TRUE(contains(m, "inside a wall")) << m;

  const auto spec_out = parse(rooms_with("  - {id: far-away, pose: [20, 0, 0]}\n"));
  m = message_of([&] { validate_sensor_poses(spec_out, *world); });
  EXPECT_TRUE(contains(m, "sensor 'far-away'")) << m;
  EXPECT_TRUE(contains(m, "outside the world")) << m;

  // Inside the grid but outside the building, or inside the solid block: unknown space.
  const auto spec_unknown = parse(rooms_with("  - {id: in-block, pose: [4, -3, 0]}\n"));
  m = message_of([&] { validate_sensor_poses(spec_unknown, *world); });
  EXPECT_TRUE(contains(m, "sensor 'in-block'")) << m;
  EXPECT_TRUE(contains(m, "unknown space")) << m;

  // Waypoints too: a leg through a wall.
  auto through = parse(rooms_with("  - {id: s0, pose: [1, -0.5, 0]}\n"));
  through.robot.waypoints = {{0.8, -0.4}, {0.2, -2.0}, {0.2, -3.5}};  // west partition
  m = message_of([&] { validate_waypoints(through, *world); });
  EXPECT_TRUE(contains(m, "robot.waypoints[2]")) << m;
  EXPECT_TRUE(contains(m, "crosses a wall")) << m;
}

TEST(ScenarioSpec, DuplicateIdsModelsAndNumbersAreChecked) {
  auto m = message_of([&] {
    parse(rooms_with("  - {id: a, pose: [1, -0.5, 0]}\n  - {id: a, pose: [1, -1, 0]}\n"));
  });
  EXPECT_TRUE(contains(m, "sensors[1].id")) << m;
  EXPECT_TRUE(contains(m, "sensor 'a': duplicate id")) << m;
  m = message_of([&] { parse(rooms_with("  - {id: b, pose: [1, -0.5, 0], model: lms200}\n")); });
  EXPECT_TRUE(contains(m, "sensors[0].model")) << m;
  EXPECT_TRUE(contains(m, "sensor 'b'")) << m;
  m = message_of([&] { parse(rooms_with("  - {id: c, pose: [1, .nan, 0]}\n")); });
  EXPECT_TRUE(contains(m, "sensors[0].pose: sensor 'c'")) << m;
  m = message_of([&] { parse(rooms_with("  - {id: d, pose: [1, -0.5]}\n")); });
  EXPECT_TRUE(contains(m, "sensors[0].pose")) << m;
  m = message_of([&] { parse(rooms_with("  - {pose: [1, -0.5, 0]}\n")); });
  EXPECT_TRUE(contains(m, "sensors[0].id: is required")) << m;

  // Specs built in code get the same checks from validate_sensor_poses.
  auto spec = parse(rooms_with("  - {id: a, pose: [1, -0.5, 0]}\n"));
  const auto world = build_world(spec);
  spec.sensors.push_back(spec.sensors[0]);
  m = message_of([&] { validate_sensor_poses(spec, *world); });
  EXPECT_TRUE(contains(m, "sensor 'a' (sensors[1]): duplicate id")) << m;
  spec.sensors[1].id = "b";
  spec.sensors[1].model = "lms200";
  m = message_of([&] { validate_sensor_poses(spec, *world); });
  EXPECT_TRUE(contains(m, "sensor 'b' (sensors[1]): unknown model")) << m;
  spec.sensors[1].model = "urg04lx";
  spec.sensors[1].guess = Pose2D{1.0, std::nan(""), 0.0};
  m = message_of([&] { validate_sensor_poses(spec, *world); });
  EXPECT_TRUE(contains(m, "sensor 'b' (sensors[1]): guess has a non-finite")) << m;
}

TEST(ScenarioSpec, GuessesRunKnobsAndRobotAreRead) {
  const auto spec = parse(
      "world: {carmen: logs/intel.log.gz, resolution: 0.1}\n"
      "robot: {trajectory: carmen, lidar: urg04lx, seed: 7, odometry_noise: {alpha3: 0.05}}\n"
      "sensors:\n"
      "  - {id: s0, pose: [1, 2, 0.5], model: utm30lx, guess: [1.25, 1.5, 0.6]}\n"
      "  - {id: s1, pose: [3, 4, -1]}\n"
      "run: {sensor_scan_period_s: 0.25, registration_period_s: 5, robot_particles: 10,\n"
      "      end_time_s: 120, max_wall_time_s: 60}\n");
  EXPECT_EQ(spec.name, "test");
  EXPECT_EQ(spec.world.carmen, fs::path("/base/logs/intel.log.gz"));
  EXPECT_EQ(spec.world.resolution, 0.1);
  EXPECT_EQ(spec.robot.trajectory, spec.world.carmen);
  EXPECT_EQ(spec.robot.lidar, "urg04lx");
  EXPECT_EQ(spec.robot.seed, 7U);
  EXPECT_EQ(spec.robot.odometry_noise.alpha3, 0.05);
  EXPECT_EQ(spec.robot.odometry_noise.alpha1, robot_sim::OdometryNoise{}.alpha1);
  ASSERT_EQ(spec.sensors.size(), 2U);
  EXPECT_EQ(spec.sensors[0].model, "utm30lx");
  ASSERT_TRUE(spec.sensors[0].guess.has_value());
  EXPECT_EQ(*spec.sensors[0].guess, (Pose2D{1.25, 1.5, 0.6}));
  EXPECT_EQ(spec.sensors[1].model, "urg04lx");  // the default
  EXPECT_FALSE(spec.sensors[1].guess.has_value());
  EXPECT_EQ(spec.run.sensor_scan_period_s, 0.25);
  EXPECT_EQ(spec.run.registration_period_s, 5.0);
  EXPECT_EQ(spec.run.robot_particles, 10U);
  EXPECT_EQ(spec.run.end_time_s, 120.0);
  EXPECT_EQ(spec.run.max_wall_time_s, 60.0);
}

TEST(ScenarioSpec, TheRobotsBackEndAndTheJointGraphAreRunKnobsThatNeedEachOther) {
  const std::string base =
      "world: {yaml: b.yaml}\nrobot: {waypoints: [[0, 0], [1, 0]]}\n"
      "sensors: [{id: s0, pose: [0, 0, 0]}]\n";
  const auto plain = parse(base);
  EXPECT_FALSE(plain.run.robot_backend);
  EXPECT_TRUE(plain.run.robot_loop_closure);
  EXPECT_FALSE(plain.run.joint_graph);
  const auto on =
      parse(base + "run: {robot_backend: true, robot_loop_closure: false, joint_graph: true}\n");
  EXPECT_TRUE(on.run.robot_backend);
  EXPECT_FALSE(on.run.robot_loop_closure);
  EXPECT_TRUE(on.run.joint_graph);
  auto m = message_of([&] { parse(base + "run: {joint_graph: true}\n"); });
  EXPECT_TRUE(contains(m, "run.joint_graph: needs run.robot_backend")) << m;
  m = message_of([&] { parse(base + "run: {robot_loop_closure: false}\n"); });
  EXPECT_TRUE(contains(m, "run.robot_loop_closure")) << m;
  m = message_of(
      [&] { parse(base + "run: {robot_backend: true, robot_uses_sensor_maps: true}\n"); });
  EXPECT_TRUE(contains(m, "run.robot_uses_sensor_maps")) << m;
}

TEST(ScenarioSpec, WorldAndRobotChoicesAreExclusive) {
  const std::string sensors = "sensors: [{id: s0, pose: [0, 0, 0]}]\n";
  const std::string robot = "robot: {waypoints: [[0, 0], [1, 0]]}\n";
  auto m = message_of([&] { parse("world: {carmen: a.log, yaml: b.yaml}\n" + robot + sensors); });
  EXPECT_TRUE(contains(m, "test.yaml: world.yaml: give exactly one")) << m;
  m = message_of([&] { parse("world: {resolution: 0.05}\n" + robot + sensors); });
  EXPECT_TRUE(contains(m, "world.carmen: give exactly one")) << m;
  m = message_of([&] { parse("world: {yaml: b.yaml}\nrobot: {trajectory: carmen}\n" + sensors); });
  EXPECT_TRUE(contains(m, "robot.trajectory")) << m;
  m = message_of([&] {
    parse("world: {yaml: b.yaml}\nrobot: {trajectory: x.log, waypoints: [[0, 0], [1, 0]]}\n" +
          sensors);
  });
  EXPECT_TRUE(contains(m, "robot.waypoints: give exactly one")) << m;
  m = message_of([&] { parse("world: {yaml: b.yaml}\n" + robot); });
  EXPECT_TRUE(contains(m, "sensors: is required")) << m;
  m = message_of([&] { parse("world: {yaml: b.yaml}\n" + robot + "sensors: []\n"); });
  EXPECT_TRUE(contains(m, "sensors: must be a non-empty list")) << m;
  m = message_of(
      [&] { parse("world: {yaml: b.yaml}\n" + robot + sensors + "run: {robot_particles: 0}\n"); });
  EXPECT_TRUE(contains(m, "run.robot_particles: must be >= 1")) << m;

  // world.image must be the image the map's YAML names.
  const auto spec = parse("world: {yaml: " + (kDir / "worlds/rooms-loop.yaml").string() +
                          ", image: other.pgm}\n" + robot + sensors);
  m = message_of([&] { (void)build_world(spec); });
  EXPECT_TRUE(contains(m, "world.image")) << m;
}

}  // namespace
}  // namespace sensornet::scenario

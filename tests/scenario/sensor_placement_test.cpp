// Generated sensor placements: every sensor where a person would mount it, checked here
// independently of the generator (its own ray casts and scan), spread out, the same for a
// seed, and the scenario file written for them loads and validates.

#include "sensornet/scenario/sensor_placement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "sensornet/sim/simulated_lidar.hpp"

namespace sensornet::scenario {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
const fs::path kDir = SENSORNET_SCENARIO_DIR;

struct Fixture {
  Fixture() : spec(load_scenario(kDir / "intel-20.yaml")), world(build_world(spec)) {
    path = robot_path(spec, world);
  }
  ScenarioSpec spec;
  std::shared_ptr<sim::World> world;
  std::vector<Point2D> path;
};

Fixture& intel() {
  static Fixture f;
  return f;
}

double nearest_wall(const sim::World& w, const Pose2D& p, double max_range) {
  double nearest = sim::kNoHit;
  for (int k = 0; k < 720; ++k)
    nearest = std::min(nearest, w.cast(p.x, p.y, k * kPi / 360.0, max_range));
  return nearest;
}

TEST(SensorPlacement, EverySensorIsWhereAPersonWouldMountIt) {
  Fixture& f = intel();
  PlacementOptions o;
  o.count = 16;
  o.seed = 4;
  const auto placed = place_sensors(f.world, f.path, o);
  ASSERT_EQ(placed.size(), 16U);
  sim::SimulatedLidar lidar(f.world, device_model("urg04lx"), 9, {"check", "laser", false});
  int corners = 0;
  for (const auto& s : placed) {
    const Pose2D& p = s.spec.pose;
    const double wall = nearest_wall(*f.world, p, 1.0);
    // The generator probes every 5 deg; a finer probe finds the wall at most a few mm closer.
    EXPECT_GE(wall, o.wall_min - 0.01) << s.spec.id;
    EXPECT_LE(wall, o.wall_max) << s.spec.id;
    // Facing into the room: straight ahead there is more than a metre of free space.
    EXPECT_GT(f.world->cast(p.x, p.y, p.theta, 1.0), 0.99) << s.spec.id << " faces a wall";
    double to_path = 1e9;
    for (const auto& q : f.path) to_path = std::min(to_path, std::hypot(q.x - p.x, q.y - p.y));
    EXPECT_LE(to_path, o.reach + 0.05) << s.spec.id;  // to a vertex; the generator, to a segment
    const auto scan = lidar.scan_at(p, Time{});
    const auto returns = std::count_if(scan.ranges.begin(), scan.ranges.end(),
                                       [](float r) { return std::isfinite(r) && r > 0.0F; });
    EXPECT_GE(returns, 200) << s.spec.id;
    EXPECT_FALSE(s.spec.guess.has_value());
    corners += s.kind == "corner";
  }
  EXPECT_GE(corners, 1);
  EXPECT_LT(corners, 16);
}

// Beside a door jamb: checked with ray casts, not the generator's cell samples. Along the
// wall, within half a metre plus half a door of the sensor on one side, a ray cast back
// towards the wall passes through its line (the opening), while straight behind the sensor
// the wall is there. Without jamb_share no sensor is called one.
TEST(SensorPlacement, JambsAreBesideAnOpeningInTheWall) {
  Fixture& f = intel();
  PlacementOptions o;
  o.count = 12;
  o.seed = 1;
  o.jamb_share = 0.25;
  const auto placed = place_sensors(f.world, f.path, o);
  int jambs = 0;
  for (const auto& s : placed) {
    if (s.kind != "jamb") continue;
    ++jambs;
    const Pose2D& p = s.spec.pose;
    // The wall behind: the direction the nearest wall is in, at the sensor's distance.
    double nearest = sim::kNoHit, behind = 0.0;
    for (int k = 0; k < 720; ++k) {
      const double a = k * kPi / 360.0;
      const double d = f.world->cast(p.x, p.y, a, 1.0);
      if (d < nearest) {
        nearest = d;
        behind = a;
      }
    }
    ASSERT_LE(nearest, o.wall_max) << s.spec.id;
    const double tx = -std::sin(behind), ty = std::cos(behind);
    bool opening = false;
    for (double side : {1.0, -1.0}) {
      for (double t = 0.1; t <= 0.5 + 0.4 && !opening; t += 0.05) {
        const double x = p.x + side * t * tx, y = p.y + side * t * ty;
        opening = f.world->cast(x, y, behind, nearest + 0.3) > nearest + 0.25;
      }
    }
    EXPECT_TRUE(opening) << s.spec.id << " at (" << p.x << ", " << p.y << "): no opening beside it";
  }
  EXPECT_EQ(jambs, 3) << "ceil(0.25 x 12) jambs asked";  // the building has more than enough
  o.jamb_share = 0.0;
  for (const auto& s : place_sensors(f.world, f.path, o)) EXPECT_NE(s.kind, "jamb") << s.spec.id;
  o.jamb_share = 1.5;
  EXPECT_THROW(place_sensors(f.world, f.path, o), std::invalid_argument);
}

TEST(SensorPlacement, SensorsAreSpreadOverTheBuilding) {
  Fixture& f = intel();
  PlacementOptions o;
  o.count = 12;
  const auto placed = place_sensors(f.world, f.path, o);
  double closest = 1e9;
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const Pose2D& a = placed[i].spec.pose;
    min_x = std::min(min_x, a.x);
    max_x = std::max(max_x, a.x);
    min_y = std::min(min_y, a.y);
    max_y = std::max(max_y, a.y);
    for (std::size_t j = i + 1; j < placed.size(); ++j) {
      const Pose2D& b = placed[j].spec.pose;
      closest = std::min(closest, std::hypot(a.x - b.x, a.y - b.y));
    }
  }
  // The Intel lab is ~30 x 30 m: twelve sensors spread over it are metres apart and span it.
  EXPECT_GT(closest, 4.0);
  EXPECT_GT(max_x - min_x, 20.0);
  EXPECT_GT(max_y - min_y, 20.0);
}

TEST(SensorPlacement, TheSameSeedGivesTheSamePlacesAndAnotherSeedOthers) {
  Fixture& f = intel();
  PlacementOptions o;
  o.count = 6;
  const auto a = place_sensors(f.world, f.path, o);
  const auto b = place_sensors(f.world, f.path, o);
  o.seed = 2;
  const auto c = place_sensors(f.world, f.path, o);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].spec.pose.x, b[i].spec.pose.x);
    EXPECT_EQ(a[i].spec.pose.theta, b[i].spec.pose.theta);
    differs = differs || a[i].spec.pose.x != c[i].spec.pose.x;
  }
  EXPECT_TRUE(differs);
}

TEST(SensorPlacement, TheWrittenScenarioLoadsAndValidates) {
  Fixture& f = intel();
  PlacementOptions o;
  o.count = 5;
  const auto placed = place_sensors(f.world, f.path, o);
  std::string dir_pattern = (fs::temp_directory_path() / "sensornet-placement-XXXXXX").string();
  ASSERT_NE(::mkdtemp(dir_pattern.data()), nullptr);
  const fs::path dir = dir_pattern;
  const fs::path file = dir / "generated.yaml";
  std::ofstream(file) << scenario_yaml(f.spec, placed, o, dir);
  const ScenarioSpec again = load_scenario(file);
  EXPECT_NO_THROW(validate_scenario(again, *f.world));
  ASSERT_EQ(again.sensors.size(), 5U);
  EXPECT_EQ(again.sensors[2].id, placed[2].spec.id);
  EXPECT_NEAR(again.sensors[2].pose.x, placed[2].spec.pose.x, 5e-4);
  EXPECT_EQ(fs::weakly_canonical(again.world.carmen), fs::weakly_canonical(f.spec.world.carmen));
  EXPECT_FALSE(again.robot.trajectory.empty());
  fs::remove_all(dir);
}

TEST(SensorPlacement, ATemplateWithoutSensorsIsEnoughToGenerateFrom) {
  const fs::path t = kDir / "templates/freiburg-101.yaml";
  EXPECT_THROW(load_scenario(t), config::ConfigError);  // a scenario to run needs sensors
  const ScenarioSpec spec = load_scenario(t, SensorList::kOptional);
  EXPECT_TRUE(spec.sensors.empty());
  const auto world = build_world(spec);
  PlacementOptions o;
  o.count = 6;
  const auto placed = place_sensors(world, robot_path(spec, world), o);
  ASSERT_EQ(placed.size(), 6U);
  const fs::path dir = fs::temp_directory_path();
  const ScenarioSpec written =
      parse_scenario(scenario_yaml(spec, placed, o, dir), "generated.yaml", dir);
  EXPECT_NO_THROW(validate_scenario(written, *world));
  EXPECT_EQ(written.sensors.size(), 6U);
}

TEST(SensorPlacement, TheWrittenScenarioKeepsTheTemplatesMirrorAndRun) {
  ScenarioSpec spec =
      load_scenario(kDir / "templates/freiburg-101-mirrored.yaml", SensorList::kOptional);
  ASSERT_TRUE(spec.world.mirror);
  ASSERT_TRUE(spec.run.register_against_world);
  spec.run.registration_period_s = 7.5;
  spec.run.end_time_s = 120.0;
  const auto world = build_world(spec);
  PlacementOptions o;
  o.count = 3;
  const auto placed = place_sensors(world, robot_path(spec, world), o);
  const fs::path dir = fs::temp_directory_path();
  const ScenarioSpec written =
      parse_scenario(scenario_yaml(spec, placed, o, dir), "generated.yaml", dir);
  EXPECT_TRUE(written.world.mirror);
  EXPECT_TRUE(written.run.register_against_world);
  EXPECT_FALSE(written.run.robot_uses_sensor_maps);
  EXPECT_EQ(written.run.registration_period_s, 7.5);
  EXPECT_EQ(written.run.end_time_s, 120.0);
  EXPECT_EQ(written.run.robot_particles, spec.run.robot_particles);
  // Every sensor in the wing the robot drives through (the original's coordinates).
  const OccupancyGrid plain = [&] {
    ScenarioSpec p = spec;
    p.world.mirror = false;
    return world_grid(p);
  }();
  for (const SensorSpec& s : written.sensors)
    EXPECT_LT(s.pose.x, plain.origin.x + plain.width * plain.resolution) << s.id;
}

TEST(SensorPlacement, ALogWhoseStampsAllRepeatIsDrivenInFileOrderWhenAskedTo) {
  // Örebro's corrected log: every FLASER stamp repeats, so skipping the unordered poses
  // leaves no path; unordered_stamps: by_index keeps all 237 in file order.
  const fs::path t = kDir / "templates/orebro.yaml";
  const ScenarioSpec spec = load_scenario(t, SensorList::kOptional);
  EXPECT_TRUE(spec.robot.stamps_by_index);
  const auto world = build_world(spec);
  EXPECT_EQ(robot_path(spec, world).size(), 237U);
  ScenarioSpec skipping = spec;
  skipping.robot.stamps_by_index = false;
  EXPECT_THROW(robot_path(skipping, world), std::runtime_error);
  const auto bad = [&](const std::string& robot) {
    return parse_scenario(
        "world: {carmen: " + spec.world.carmen.string() + "}\nrobot: " + robot + "\n", "bad.yaml",
        "/", SensorList::kOptional);
  };
  EXPECT_THROW(bad("{trajectory: carmen, unordered_stamps: sometimes}"), config::ConfigError);
  EXPECT_THROW(bad("{waypoints: [[0, 0], [1, 0]], unordered_stamps: by_index}"),
               config::ConfigError);
}

TEST(SensorPlacement, ImpossibleRequestsAreErrorsSayingWhy) {
  Fixture& f = intel();
  PlacementOptions o;
  o.count = 3;
  o.reach = 0.01;  // within 1 cm of the path and 0.15 m off a wall: nowhere
  o.candidates_per_sensor = 1;
  try {
    place_sensors(f.world, f.path, o);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("acceptable places for 3 sensors"), std::string::npos)
        << e.what();
  }
  o = {};
  o.wall_max = 0.1;
  EXPECT_THROW(place_sensors(f.world, f.path, o), std::invalid_argument);
  o = {};
  o.model = "lidar9000";
  EXPECT_THROW(place_sensors(f.world, f.path, o), std::invalid_argument);
  EXPECT_THROW(place_sensors(f.world, {}, PlacementOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace sensornet::scenario

#include "sensornet/scenario/scenario_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "sensornet/config/checks.hpp"
#include "sensornet/config/dds_section.hpp"  // read_config_text
#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mapping/map_png.hpp"
#include "sensornet/worlds/carmen_world.hpp"

namespace sensornet::scenario {
namespace {

using config::Check;
using config::ConfigError;
using config::ConfigNode;
using config::not_empty;
using config::resolve;

const Check<double> kPositive = config::positive;
const Check<double> kNonNegative = config::non_negative;

const Check<double> kFinite = config::finite;

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

bool finite(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

WorldSpec read_world(const ConfigNode& root, const std::filesystem::path& base) {
  if (!root.has("world")) throw root.error("world", "is required");
  const ConfigNode node = root["world"];
  WorldSpec w;
  w.mirror = node.get("mirror", w.mirror);
  const bool carmen = node.has("carmen");
  const bool yaml = node.has("yaml");
  if (carmen == yaml) {
    throw node.error(carmen ? "yaml" : "carmen",
                     "give exactly one of world.carmen (a corrected CARMEN log) or world.yaml "
                     "(a map_server map)");
  }
  if (carmen) {
    w.kind = WorldSpec::Kind::kCarmen;
    w.carmen = resolve(node.require<std::string>("carmen", not_empty), base);
    w.resolution = node.get("resolution", w.resolution, config::in_range(0.01, 1.0));
    if (node.has("image")) throw node.error("image", "goes with world.yaml, not world.carmen");
  } else {
    w.kind = WorldSpec::Kind::kMapFile;
    w.yaml = resolve(node.require<std::string>("yaml", not_empty), base);
    if (node.has("image")) w.image = resolve(node.require<std::string>("image", not_empty), base);
    if (node.has("resolution")) {
      throw node.error("resolution", "goes with world.carmen (a map file has its own)");
    }
  }
  return w;
}

RobotSpec read_robot(const ConfigNode& root, const std::filesystem::path& base,
                     const WorldSpec& world) {
  if (!root.has("robot")) throw root.error("robot", "is required");
  const ConfigNode node = root["robot"];
  RobotSpec r;
  const bool trajectory = node.has("trajectory");
  const bool waypoints = node.has("waypoints");
  if (trajectory == waypoints) {
    throw node.error(trajectory ? "waypoints" : "trajectory",
                     "give exactly one of robot.trajectory or robot.waypoints");
  }
  if (trajectory) {
    const auto t = node.require<std::string>("trajectory", not_empty);
    if (t == "carmen") {
      if (world.kind != WorldSpec::Kind::kCarmen) {
        throw node.error("trajectory",
                         "'carmen' is the world's log, and world is not a CARMEN log");
      }
      r.trajectory = world.carmen;
    } else {
      r.trajectory = resolve(t, base);
    }
  } else {
    const auto points = node.require<std::vector<std::vector<double>>>("waypoints");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      if (p.size() != 2 || !std::isfinite(p[0]) || !std::isfinite(p[1])) {
        throw node.error("waypoints",
                         "point " + std::to_string(i) + " must be [x, y] (two finite numbers)");
      }
      r.waypoints.push_back({p[0], p[1]});
    }
    if (r.waypoints.size() < 2) throw node.error("waypoints", "needs at least two points");
  }
  r.speed = node.get("speed", r.speed, kPositive);
  r.max_angular_rate = node.get("max_angular_rate", r.max_angular_rate, kPositive);
  if (node.has("initial_heading")) {
    if (trajectory) throw node.error("initial_heading", "goes with robot.waypoints");
    r.initial_heading = node.require<double>("initial_heading", kFinite);
  }
  r.lidar = node.get("lidar", r.lidar, Check<std::string>([](const std::string& v) {
                       return known_model(v) ? std::string()
                                             : "unknown model '" + v + "' (urg04lx, utm30lx)";
                     }));
  r.seed = node.get("seed", r.seed);
  if (node.has("unordered_stamps")) {
    if (!trajectory) throw node.error("unordered_stamps", "goes with robot.trajectory");
    const auto u = node.require<std::string>("unordered_stamps", not_empty);
    if (u != "skip" && u != "by_index") {
      throw node.error("unordered_stamps", "must be skip or by_index, not '" + u + "'");
    }
    r.stamps_by_index = u == "by_index";
  }

  const ConfigNode noise = node["odometry_noise"];
  auto& n = r.odometry_noise;
  n.alpha1 = noise.get("alpha1", n.alpha1, kNonNegative);
  n.alpha2 = noise.get("alpha2", n.alpha2, kNonNegative);
  n.alpha3 = noise.get("alpha3", n.alpha3, kNonNegative);
  n.alpha4 = noise.get("alpha4", n.alpha4, kNonNegative);
  n.scale_error = noise.get("scale_error", n.scale_error, Check<double>([](const double& v) {
                              return v > -1.0 && std::isfinite(v) ? "" : "must be > -1";
                            }));
  n.heading_drift = noise.get("heading_drift", n.heading_drift, kFinite);
  return r;
}

std::vector<SensorSpec> read_sensors(const ConfigNode& root, SensorList sensors_wanted) {
  const bool optional = sensors_wanted == SensorList::kOptional;
  if (!root.has("sensors")) {
    if (optional) return {};
    throw root.error("sensors", "is required (a list of sensors)");
  }
  const ConfigNode list = root["sensors"];
  if (!list.is_sequence() || (list.size() == 0 && !optional)) {
    throw root.error("sensors", "must be a non-empty list of {id, pose, model[, guess]}");
  }
  std::vector<SensorSpec> sensors;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode node = list.at(i);
    SensorSpec s;
    s.id = node.require<std::string>("id", not_empty);
    const std::string who = "sensor '" + s.id + "': ";
    if (!ids.insert(s.id).second) throw node.error("id", who + "duplicate id");
    s.pose = config::require_pose(node, "pose", who);
    s.model = node.get("model", s.model, Check<std::string>([&who](const std::string& v) {
                         return known_model(v)
                                    ? std::string()
                                    : who + "unknown model '" + v + "' (urg04lx, utm30lx)";
                       }));
    if (node.has("guess")) s.guess = config::require_pose(node, "guess", who);
    try {
      node.reject_unknown();
    } catch (const ConfigError& e) {
      throw ConfigError(std::string(e.what()) + " (sensor '" + s.id + "')");
    }
    sensors.push_back(std::move(s));
  }
  return sensors;
}

RunSpec read_run(const ConfigNode& root) {
  const ConfigNode node = root["run"];
  RunSpec r;
  r.sensor_scan_period_s = node.get("sensor_scan_period_s", r.sensor_scan_period_s, kPositive);
  r.registration_period_s = node.get("registration_period_s", r.registration_period_s, kPositive);
  r.robot_particles =
      node.get("robot_particles", r.robot_particles, Check<uint32_t>([](const uint32_t& v) {
                 return v >= 1 ? std::string() : std::string("must be >= 1");
               }));
  if (node.has("end_time_s")) r.end_time_s = node.require<double>("end_time_s", kPositive);
  if (node.has("max_wall_time_s")) {
    r.max_wall_time_s = node.require<double>("max_wall_time_s", kPositive);
  }
  r.register_against_world = node.get("register_against_world", r.register_against_world);
  r.robot_uses_sensor_maps = node.get("robot_uses_sensor_maps", r.robot_uses_sensor_maps);
  r.robot_backend = node.get("robot_backend", r.robot_backend);
  r.joint_graph = node.get("joint_graph", r.joint_graph);
  r.robot_loop_closure = node.get("robot_loop_closure", r.robot_loop_closure);
  return r;
}

ConfigError sensor_error(const ScenarioSpec& spec, std::size_t i, const std::string& what) {
  const std::string source = spec.source.empty() ? "scenario" : spec.source.string();
  return ConfigError(source + ": sensor '" + spec.sensors[i].id + "' (sensors[" +
                     std::to_string(i) + "]): " + what);
}

// Why a point cannot hold a sensor or the robot, or "" when it can.
std::string where_wrong(const sim::World& world, double x, double y) {
  const std::string at = "(" + fmt(x) + ", " + fmt(y) + ")";
  if (!world.inside(x, y)) {
    const auto b = world.bounds();
    return at + " is outside the world (x in [" + fmt(b.min_x) + ", " + fmt(b.max_x) + "], y in [" +
           fmt(b.min_y) + ", " + fmt(b.max_y) + "])";
  }
  if (world.occupied(x, y)) return at + " is inside a wall cell";
  if (world.unknown(x, y)) {
    return at +
           " is in unknown space (never observed when the world was made: outside the "
           "building or inside a solid block)";
  }
  return {};
}

}  // namespace

bool known_model(const std::string& name) { return name == "urg04lx" || name == "utm30lx"; }

sim::DeviceModel device_model(const std::string& name) {
  if (name == "urg04lx") return sim::DeviceModel::urg_04lx_ug01();
  if (name == "utm30lx") return sim::DeviceModel::utm_30lx();
  throw std::invalid_argument("unknown lidar model '" + name + "' (urg04lx, utm30lx)");
}

ScenarioSpec parse_scenario(const std::string& yaml, const std::string& source_name,
                            const std::filesystem::path& base_dir, SensorList sensors) {
  const ConfigNode root = ConfigNode::load_string(yaml, source_name);
  ScenarioSpec spec;
  spec.source = source_name;
  spec.name = root.get("name", std::filesystem::path(source_name).stem().string(),
                       Check<std::string>(not_empty));
  spec.world = read_world(root, base_dir);
  spec.robot = read_robot(root, base_dir, spec.world);
  spec.sensors = read_sensors(root, sensors);
  spec.run = read_run(root);
  root.reject_unknown();
  check_run(spec);
  return spec;
}

ScenarioSpec load_scenario(const std::filesystem::path& file, SensorList sensors) {
  return parse_scenario(config::read_config_text(file), file.string(), file.parent_path(), sensors);
}

std::shared_ptr<sim::World> build_world(const ScenarioSpec& spec) {
  return std::make_shared<sim::World>(world_grid(spec));
}

namespace {

// The grid beside its mirror image across its right edge: cell (w + i, y) is (w - 1 - i, y).
OccupancyGrid beside_its_mirror(OccupancyGrid g) {
  const std::size_t w = g.width;
  std::vector<int8_t> data(2 * w * g.height);
  for (std::size_t y = 0; y < g.height; ++y) {
    for (std::size_t x = 0; x < w; ++x) {
      const int8_t v = g.data[y * w + x];
      data[y * 2 * w + x] = v;
      data[y * 2 * w + 2 * w - 1 - x] = v;
    }
  }
  g.width = static_cast<uint32_t>(2 * w);
  g.data = std::move(data);
  return g;
}

OccupancyGrid unmirrored_world_grid(const ScenarioSpec& spec) {
  const WorldSpec& w = spec.world;
  if (w.kind == WorldSpec::Kind::kCarmen) {
    worlds::CarmenWorldOptions options;
    options.resolution = w.resolution;
    return worlds::map_carmen_log(w.carmen, options);
  }
  if (!w.image.empty()) {
    // map_server's YAML names its image; a second name in the scenario could only disagree.
    std::string named;
    try {
      named = YAML::LoadFile(w.yaml.string())["image"].as<std::string>();
    } catch (const YAML::Exception& e) {
      throw mapping::MapFileError(w.yaml.string() + ": cannot read its image key: " + e.what());
    }
    const auto named_path = resolve(named, w.yaml.parent_path());
    std::error_code ec1;
    std::error_code ec2;
    if (std::filesystem::weakly_canonical(named_path, ec1) !=
        std::filesystem::weakly_canonical(w.image, ec2)) {
      throw ConfigError(spec.source.string() + ": world.image: " + w.image.string() +
                        " is not the image " + w.yaml.string() + " names (" + named_path.string() +
                        ")");
    }
  }
  return mapping::load_map(w.yaml, &mapping::opencv_image_codec());
}

}  // namespace

OccupancyGrid world_grid(const ScenarioSpec& spec) {
  OccupancyGrid g = unmirrored_world_grid(spec);
  return spec.world.mirror ? beside_its_mirror(std::move(g)) : g;
}

void validate_sensor_poses(const ScenarioSpec& spec, const sim::World& world) {
  std::set<std::string> ids;
  for (std::size_t i = 0; i < spec.sensors.size(); ++i) {
    const SensorSpec& s = spec.sensors[i];
    if (s.id.empty()) throw sensor_error(spec, i, "empty id");
    if (!ids.insert(s.id).second) throw sensor_error(spec, i, "duplicate id");
    if (!known_model(s.model)) {
      throw sensor_error(spec, i, "unknown model '" + s.model + "' (urg04lx, utm30lx)");
    }
    if (!finite(s.pose)) throw sensor_error(spec, i, "pose has a non-finite number");
    if (s.guess && !finite(*s.guess)) throw sensor_error(spec, i, "guess has a non-finite number");
    if (const auto what = where_wrong(world, s.pose.x, s.pose.y); !what.empty()) {
      throw sensor_error(spec, i, "pose " + what);
    }
  }
}

void validate_waypoints(const ScenarioSpec& spec, const sim::World& world) {
  const auto& points = spec.robot.waypoints;
  const std::string source = spec.source.empty() ? "scenario" : spec.source.string();
  const auto fail = [&](std::size_t i, const std::string& what) {
    return ConfigError(source + ": robot.waypoints[" + std::to_string(i) + "]: " + what);
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point2D& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw fail(i, "non-finite number");
    if (const auto what = where_wrong(world, p.x, p.y); !what.empty()) throw fail(i, what);
    if (i == 0) continue;
    const Point2D& q = points[i - 1];
    const double length = std::hypot(p.x - q.x, p.y - q.y);
    if (length <= 0.0) continue;
    // Exact ray casting: any wall cell the straight leg passes through is a hit.
    const double hit = world.cast(q.x, q.y, std::atan2(p.y - q.y, p.x - q.x), length);
    if (hit <= length) {
      throw fail(i, "the leg from waypoint " + std::to_string(i - 1) + " crosses a wall " +
                        fmt(hit) + " m along it");
    }
  }
}

void check_run(const ScenarioSpec& spec) {
  const std::string source = spec.source.empty() ? "scenario" : spec.source.string();
  const RunSpec& r = spec.run;
  auto fail = [&](const char* key, const std::string& what) {
    throw ConfigError(source + ": run." + key + ": " + what);
  };
  if (!r.robot_loop_closure && !r.robot_backend) {
    fail("robot_loop_closure", "is the back end's; needs run.robot_backend: true");
  }
  if (r.joint_graph && !r.robot_backend) {
    fail("joint_graph", "needs run.robot_backend: true (the graph is the back end's)");
  }
  if (r.robot_backend && r.robot_uses_sensor_maps) {
    fail("robot_uses_sensor_maps",
         "the sensor maps weigh the particle filter's particles, which run.robot_backend does "
         "not run; use one or the other");
  }
}

void validate_scenario(const ScenarioSpec& spec, const sim::World& world) {
  validate_sensor_poses(spec, world);
  validate_waypoints(spec, world);
}

robot_sim::SimRobotOptions robot_options(const ScenarioSpec& spec,
                                         std::shared_ptr<const sim::World> world) {
  robot_sim::SimRobotOptions o;
  o.world = std::move(world);
  const RobotSpec& r = spec.robot;
  if (r.trajectory.empty()) {
    o.waypoints = r.waypoints;
    o.initial_heading = r.initial_heading;
  } else {
    robot_sim::CarmenTrajectoryOptions t;
    if (r.stamps_by_index) t.unordered = robot_sim::UnorderedStamps::kByIndex;
    o.trajectory = robot_sim::load_carmen_trajectory(r.trajectory, t);
  }
  o.speed = r.speed;
  o.max_angular_rate = r.max_angular_rate;
  o.lidar = device_model(r.lidar);
  o.noise = r.odometry_noise;
  o.seed = r.seed;
  o.robot_id = "robot";
  o.sensor_id = "robot";
  return o;
}

}  // namespace sensornet::scenario

#include "sensornet/scenario/sensor_placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "sensornet/sim/simulated_lidar.hpp"

namespace sensornet::scenario {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kProbeRays = 72;     // every 5 deg: the wall distance and its direction
constexpr double kNearWall = 0.5;  // m: a ray this short meets a wall beside the sensor
// A jamb: the wall behind the sensor ends within kNearWall along it, and the opening beyond
// is at least a door wide (0.8 m: a standard interior door's clear width is 0.8-0.9 m),
// while the wall goes on for kNearWall the other way.
constexpr double kDoorWidth = 0.8;
constexpr double kStep = 0.05;  // m between samples along the wall

double distance_to_path(const Point2D& p, const std::vector<Point2D>& path) {
  double best = std::hypot(p.x - path.front().x, p.y - path.front().y);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Point2D& a = path[i - 1];
    const Point2D& b = path[i];
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    const double t =
        len2 > 0.0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy)));
  }
  return best;
}

struct Probe {
  double nearest = 0.0;    // m to the nearest wall
  double away = 0.0;       // rad: straight away from the walls within kNearWall
  double wall_span = 0.0;  // rad of directions whose rays meet a wall within kNearWall
};

Probe probe(const sim::World& world, const Point2D& p) {
  Probe r;
  r.nearest = std::numeric_limits<double>::infinity();
  double sx = 0.0;
  double sy = 0.0;
  int near = 0;
  for (int k = 0; k < kProbeRays; ++k) {
    const double a = 2.0 * kPi * k / kProbeRays;
    const double d = world.cast(p.x, p.y, a, kNearWall);
    r.nearest = std::min(r.nearest, d);
    if (d < kNearWall) {
      // Closer walls push harder: a corner's bisector, a wall's normal.
      const double w = (kNearWall - d) / kNearWall;
      sx -= w * std::cos(a);
      sy -= w * std::sin(a);
      ++near;
    }
  }
  r.away = std::atan2(sy, sx);
  r.wall_span = 2.0 * kPi * near / kProbeRays;
  return r;
}

// Whether the place `p`, `nearest` from a plain wall and facing `away` from it, is beside a
// door jamb (see kDoorWidth). Looked at in strips across the wall, each kStep further along
// it: a strip has the wall when a ray from the sensor's line back towards the wall meets it
// within a few centimetres of `nearest` (walls drawn from scans waver by a cell or two), and
// is open when everything from there to kNearWall beyond the wall's line is observed free
// space (a doorway leads into another room, not into unknown ground).
bool beside_jamb(const sim::World& world, const Point2D& p, double nearest, double away) {
  const double ux = std::cos(away), uy = std::sin(away);  // into the room
  const double tx = -uy, ty = ux;                         // along the wall
  const double back = std::atan2(-uy, -ux);
  auto wall_at = [&](double s) {
    return world.cast(p.x + tx * s, p.y + ty * s, back, nearest + 3.0 * kStep) <
           nearest + 3.0 * kStep;
  };
  auto open_at = [&](double s) {
    for (double d = 0.0; d <= nearest + kNearWall; d += kStep) {
      const double x = p.x + tx * s - ux * d, y = p.y + ty * s - uy * d;
      if (!world.inside(x, y) || world.occupied(x, y) || world.unknown(x, y)) return false;
    }
    return true;
  };
  for (const double side : {1.0, -1.0}) {
    double end = -1.0;
    for (double s = 0.0; s <= kNearWall; s += kStep) {
      if (!wall_at(side * s)) {
        end = s;
        break;
      }
    }
    if (end < 0.0) continue;
    bool opening = true;
    for (double s = end; s <= end + kDoorWidth && opening; s += kStep) opening = open_at(side * s);
    bool goes_on = true;
    for (double s = 0.0; s <= kNearWall && goes_on; s += kStep) goes_on = wall_at(-side * s);
    if (opening && goes_on) return true;
  }
  return false;
}

}  // namespace

void PlacementOptions::validate() const {
  const auto fail = [](const char* field, const std::string& why) {
    throw std::invalid_argument(std::string("placement ") + field + ": " + why);
  };
  if (count < 1) fail("count", "at least 1 sensor");
  if (!known_model(model)) fail("model", "unknown model '" + model + "'");
  if (!(wall_min > 0.0 && wall_max > wall_min && wall_max < kNearWall)) {
    fail("wall_min/wall_max", "need 0 < wall_min < wall_max < 0.5 m");
  }
  if (!(reach > 0.0)) fail("reach", "must be > 0");
  if (!(min_ahead >= 0.0)) fail("min_ahead", "must be >= 0");
  if (!(heading_jitter >= 0.0 && heading_jitter <= kPi))
    fail("heading_jitter", "must be in [0, pi]");
  if (!(min_returns >= 0.0 && min_returns <= 1.0)) fail("min_returns", "must be in [0, 1]");
  if (candidates_per_sensor < 1) fail("candidates_per_sensor", "at least 1");
  if (!(corner_share >= 0.0 && corner_share <= 1.0)) fail("corner_share", "must be in [0, 1]");
  if (!(jamb_share >= 0.0 && jamb_share <= 1.0)) fail("jamb_share", "must be in [0, 1]");
}

std::vector<Point2D> robot_path(const ScenarioSpec& spec, std::shared_ptr<const sim::World> world) {
  const robot_sim::SimRobotOptions ro = robot_options(spec, std::move(world));
  std::vector<Point2D> path = ro.waypoints;
  for (const auto& p : ro.trajectory) path.push_back({p.pose.x, p.pose.y});
  return path;
}

std::vector<PlacedSensor> place_sensors(std::shared_ptr<const sim::World> world,
                                        const std::vector<Point2D>& path,
                                        const PlacementOptions& options) {
  options.validate();
  if (path.empty()) throw std::invalid_argument("placement: the robot's path is empty");
  // Candidates are drawn near the path: a box around it, grown by the reach.
  double min_x = path.front().x, max_x = min_x, min_y = path.front().y, max_y = min_y;
  for (const auto& p : path) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> ux(min_x - options.reach, max_x + options.reach);
  std::uniform_real_distribution<double> uy(min_y - options.reach, max_y + options.reach);
  std::uniform_real_distribution<double> jitter(-options.heading_jitter, options.heading_jitter);
  const sim::DeviceModel model = device_model(options.model);
  sim::SimulatedLidar lidar(world, model, options.seed, {"placement", "laser", false});
  const std::size_t wanted = options.count * options.candidates_per_sensor;
  // Bounded: a building where few places qualify must end with an error, not a hang.
  const std::size_t max_draws = wanted * 2000;
  std::vector<PlacedSensor> accepted;
  for (std::size_t draw = 0; draw < max_draws && accepted.size() < wanted; ++draw) {
    // On the millimetre lattice the scenario file is written with: the pose checked is
    // the pose read back.
    const auto mm = [](double v) { return std::round(v * 1000.0) / 1000.0; };
    const Point2D p{mm(ux(rng)), mm(uy(rng))};
    const double heading_noise = jitter(rng);
    if (!world->inside(p.x, p.y) || world->occupied(p.x, p.y) || world->unknown(p.x, p.y)) continue;
    const Probe pr = probe(*world, p);
    if (!(pr.nearest >= options.wall_min && pr.nearest <= options.wall_max)) continue;
    const double to_path = distance_to_path(p, path);
    if (to_path > options.reach) continue;
    const Pose2D pose{p.x, p.y, mm(std::remainder(pr.away + heading_noise, 2.0 * kPi))};
    if (world->cast(pose.x, pose.y, pose.theta, options.min_ahead) < options.min_ahead) continue;
    const LaserScan scan = lidar.scan_at(pose, Time{});
    const auto returned = std::count_if(scan.ranges.begin(), scan.ranges.end(), [&](float r) {
      return std::isfinite(r) && r > model.range_min && r < model.range_max;
    });
    const double fraction = static_cast<double>(returned) / static_cast<double>(model.beams);
    if (fraction < options.min_returns) continue;
    PlacedSensor s;
    s.spec.pose = pose;
    s.spec.model = options.model;
    s.kind = pr.wall_span > kPi ? "corner" : "wall";  // a plain wall spans ~0.73 pi
    if (s.kind == "wall" && options.jamb_share > 0.0 &&
        beside_jamb(*world, p, pr.nearest, pr.away)) {
      s.kind = "jamb";
    }
    s.path_distance = to_path;
    s.returns = fraction;
    accepted.push_back(std::move(s));
  }
  if (accepted.size() < options.count) {
    throw std::runtime_error(fmt::format(
        "placement: only {} acceptable places for {} sensors (walls {}-{} m away, within {} m "
        "of the path, {:.0f} % of the beams returning)",
        accepted.size(), options.count, options.wall_min, options.wall_max, options.reach,
        100.0 * options.min_returns));
  }
  // Farthest-point selection: each next sensor is the acceptable place farthest from those
  // chosen, so the sensors cover the building instead of bunching where places abound. A
  // third of them (options.corner_share) are taken from the corners while there are any:
  // a corner overlooks a whole room, and people mount there as often as on a wall.
  const auto corner_quota = static_cast<std::size_t>(
      std::ceil(options.corner_share * static_cast<double>(options.count)));
  const auto jamb_quota =
      static_cast<std::size_t>(std::ceil(options.jamb_share * static_cast<double>(options.count)));
  std::size_t jambs = 0;
  std::vector<PlacedSensor> chosen;
  std::vector<double> gap(accepted.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> taken(accepted.size(), false);
  std::size_t corners = 0;
  for (std::size_t n = 0; n < options.count; ++n) {
    const bool want_corner = corners < corner_quota;
    const bool want_jamb = !want_corner && jambs < jamb_quota;
    std::size_t pick = accepted.size();
    for (int pass = 0; pass < 2 && pick == accepted.size(); ++pass) {
      for (std::size_t i = 0; i < accepted.size(); ++i) {
        if (taken[i] || (pass == 0 && want_corner && accepted[i].kind != "corner") ||
            (pass == 0 && want_jamb && accepted[i].kind != "jamb")) {
          continue;
        }
        if (pick == accepted.size() || gap[i] > gap[pick]) pick = i;
      }
    }
    taken[pick] = true;
    corners += accepted[pick].kind == "corner";
    jambs += accepted[pick].kind == "jamb";
    chosen.push_back(accepted[pick]);
    const Pose2D& c = accepted[pick].spec.pose;
    for (std::size_t i = 0; i < accepted.size(); ++i) {
      const Pose2D& q = accepted[i].spec.pose;
      gap[i] = std::min(gap[i], std::hypot(q.x - c.x, q.y - c.y));
    }
  }
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    chosen[i].spec.id = fmt::format("g{:02d}-{}", i, chosen[i].kind);
  }
  return chosen;
}

std::string scenario_yaml(const ScenarioSpec& spec, const std::vector<PlacedSensor>& sensors,
                          const PlacementOptions& options, const std::filesystem::path& file_dir) {
  const auto rel = [&](const std::filesystem::path& p) {
    return std::filesystem::relative(std::filesystem::absolute(p),
                                     std::filesystem::absolute(file_dir))
        .generic_string();
  };
  std::ostringstream y;
  y << fmt::format(
      "# Generated by sensornet-scenario --generate (seed {}): {} {} sensors, each on a wall\n"
      "# or in a corner {}-{} m off it, facing into the room (within {:.0f} deg of straight\n"
      "# away from the walls, {} m free ahead), within {} m of the robot's path, at least\n"
      "# {:.0f} % of its beams returning; spread over the building by farthest-point\n"
      "# selection, a third in corners; no guesses.\n",
      options.seed, sensors.size(), options.model, options.wall_min, options.wall_max,
      options.heading_jitter * 180.0 / kPi, options.min_ahead, options.reach,
      100.0 * options.min_returns);
  if (options.jamb_share > 0.0) {
    y << fmt::format(
        "# {:.0f} % of them beside door jambs, after the corners: the wall ends within {} m\n"
        "# of the sensor at an opening at least {} m wide (a door, or a wider passage).\n",
        100.0 * options.jamb_share, kNearWall, kDoorWidth);
  }
  y << "\n";
  y << "name: " << (spec.name.empty() ? "generated" : spec.name) << "-generated-" << options.seed
    << "\n\nworld:\n";
  if (spec.world.kind == WorldSpec::Kind::kCarmen) {
    y << "  carmen: " << rel(spec.world.carmen) << "\n  resolution: " << spec.world.resolution
      << "\n";
  } else {
    y << "  yaml: " << rel(spec.world.yaml) << "\n";
  }
  if (spec.world.mirror) y << "  mirror: true\n";
  y << "\nrobot:\n";
  if (!spec.robot.trajectory.empty()) {
    y << "  trajectory: "
      << (spec.world.kind == WorldSpec::Kind::kCarmen && spec.robot.trajectory == spec.world.carmen
              ? std::string("carmen")
              : rel(spec.robot.trajectory))
      << "\n";
    if (spec.robot.stamps_by_index) y << "  unordered_stamps: by_index\n";
  } else {
    y << "  waypoints: [";
    for (std::size_t i = 0; i < spec.robot.waypoints.size(); ++i) {
      y << (i ? ", " : "")
        << fmt::format("[{:.3f}, {:.3f}]", spec.robot.waypoints[i].x, spec.robot.waypoints[i].y);
    }
    y << "]\n  speed: " << spec.robot.speed << "\n";
  }
  y << "  lidar: " << spec.robot.lidar << "\n  seed: " << spec.robot.seed << "\n\nsensors:\n";
  for (const auto& s : sensors) {
    y << fmt::format(
        "  - {{id: {}, model: {}, pose: [{:.3f}, {:.3f}, {:.3f}]}}  # {}, {:.1f} m "
        "from the path, {:.0f} % returns\n",
        s.spec.id, s.spec.model, s.spec.pose.x, s.spec.pose.y, s.spec.pose.theta, s.kind,
        s.path_distance, 100.0 * s.returns);
  }
  // The template's run, so the scenario runs as the template would.
  const RunSpec& r = spec.run;
  y << fmt::format(
      "\nrun:\n  sensor_scan_period_s: {}\n  registration_period_s: {}\n  robot_particles: {}\n",
      r.sensor_scan_period_s, r.registration_period_s, r.robot_particles);
  if (r.end_time_s) y << fmt::format("  end_time_s: {}\n", *r.end_time_s);
  if (r.max_wall_time_s) y << fmt::format("  max_wall_time_s: {}\n", *r.max_wall_time_s);
  y << "  register_against_world: " << (r.register_against_world ? "true" : "false")
    << "\n  robot_uses_sensor_maps: " << (r.robot_uses_sensor_maps ? "true" : "false")
    << "\n  robot_backend: " << (r.robot_backend ? "true" : "false")
    << "\n  robot_loop_closure: " << (r.robot_loop_closure ? "true" : "false")
    << "\n  joint_graph: " << (r.joint_graph ? "true" : "false") << "\n";
  return y.str();
}

}  // namespace sensornet::scenario

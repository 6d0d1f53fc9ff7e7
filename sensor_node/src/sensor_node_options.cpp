#include "sensornet/sensor_node/sensor_node_options.hpp"

#include "sensornet/config/checks.hpp"
#include "sensornet/config/config_node.hpp"
#include "sensornet/config/dds_section.hpp"

namespace sensornet::sensor_node {
namespace {

using config::Check;
using config::ConfigNode;
using config::one_of;
using config::read_path;
using config::read_pose;

Check<double> positive = config::positive;
Check<double> non_negative = config::non_negative;

void read_sim(const ConfigNode& node, const std::filesystem::path& base, SimSourceOptions& o) {
  const ConfigNode world = node["world"];
  o.world_carmen = read_path(world, "carmen", base);
  o.world_yaml = read_path(world, "yaml", base);
  o.world_resolution = world.get("resolution", o.world_resolution, positive);
  o.model = node.get("model", o.model, one_of({"urg04lx", "utm30lx"}));
  o.pose = read_pose(node, "pose", o.pose);
  o.seed = node.get("seed", o.seed);
  o.realtime = node.get("realtime", o.realtime);
  o.max_scans = node.get("max_scans", o.max_scans);
  o.scan_interval = node.get<uint32_t>("scan_interval", o.scan_interval, [](const uint32_t& v) {
    return v <= 9 ? std::string() : std::string("must be 0..9 (SCIP 2.0's scan interval)");
  });
  const ConfigNode walkers = node["walkers"];
  for (std::size_t i = 0; i < walkers.size(); ++i) {
    const ConfigNode w = walkers.at(i);
    WalkerOptions walker;
    walker.radius = w.get("radius", walker.radius, positive);
    walker.speed = w.get("speed", walker.speed, positive);
    const auto path = w.require<std::vector<std::vector<double>>>("path");
    for (const auto& p : path) {
      if (p.size() != 2) throw w.error("path", "each point must be [x, y]");
      walker.path.push_back({p[0], p[1]});
    }
    if (walker.path.size() < 2) throw w.error("path", "needs at least two points");
    o.walkers.push_back(walker);
  }
}

}  // namespace

SensorNodeOptions parse_sensor_node_options(const std::string& yaml, const std::string& source_name,
                                            const std::filesystem::path& base_dir) {
  const ConfigNode root = ConfigNode::load_string(yaml, source_name);
  SensorNodeOptions o;
  o.node_id = root.require<std::string>("node_id", config::not_empty);
  o.log_level = root.get("log_level", o.log_level, config::log_level());

  o.dds = config::read_dds_section(root, o.dds);
  o.input = validation::read_input_section(root, o.input);

  const ConfigNode source = root["source"];
  const auto type = source.get("type", std::string("sim"), one_of({"sim", "hokuyo", "carmen"}));
  // Every section is checked, so that a typo in one not in use is still caught.
  const ConfigNode sim = source["sim"];
  read_sim(sim, base_dir, o.source.sim);
  if (type == "sim") {
    o.source.kind = SourceOptions::Kind::kSim;
    if (o.source.sim.world_carmen.empty() == o.source.sim.world_yaml.empty()) {
      throw sim.error("world", "give exactly one of carmen or yaml");
    }
  }
  const ConfigNode hokuyo = source["hokuyo"];
  if (type == "hokuyo") o.source.kind = SourceOptions::Kind::kHokuyo;
  o.source.hokuyo.device = hokuyo.get("device", o.source.hokuyo.device);
  o.source.hokuyo.baud = hokuyo.get<int>("baud", o.source.hokuyo.baud, [](const int& b) {
    return b > 0 ? std::string() : std::string("must be > 0");
  });
  o.source.hokuyo.continuous = hokuyo.get("mode", std::string("continuous"),
                                          one_of({"continuous", "single"})) == "continuous";
  const ConfigNode carmen = source["carmen"];
  o.source.carmen.file = read_path(carmen, "file", base_dir);
  o.source.carmen.rate = carmen.get("rate", o.source.carmen.rate, non_negative);
  if (type == "carmen") {
    o.source.kind = SourceOptions::Kind::kCarmen;
    if (o.source.carmen.file.empty()) throw carmen.error("file", "is required for type carmen");
  }

  o.mounting = read_pose(root, "mounting", o.mounting);
  if (root.has("initial_guess")) o.initial_guess = read_pose(root, "initial_guess", {});

  const ConfigNode map = root["map"];
  o.map.resolution = map.get("resolution", o.map.resolution, config::in_range(0.005, 1.0));
  o.map.size = map.get("size", o.map.size, config::in_range(1.0, 200.0));
  o.map.range_cutoff = map.get("range_cutoff", o.map.range_cutoff, positive);
  o.map.no_return_clear = map.get("no_return_clear", o.map.no_return_clear, non_negative);

  const ConfigNode publish = root["publish"];
  o.publish.map_rate_hz = publish.get("map_rate_hz", o.publish.map_rate_hz, positive);
  o.publish.map_change_fraction =
      publish.get("map_change_fraction", o.publish.map_change_fraction, config::in_range(0, 1));
  o.publish.status_rate_hz = publish.get("status_rate_hz", o.publish.status_rate_hz, positive);

  const ConfigNode motion = root["motion"];
  o.motion.enabled = motion.get("enabled", o.motion.enabled);
  o.motion.warmup_scans = motion.get("warmup_scans", o.motion.warmup_scans);
  o.motion.free_probability =
      motion.get("free_probability", o.motion.free_probability, config::in_range(0.0, 0.5));
  o.motion.min_points = motion.get("min_points", o.motion.min_points);

  root.reject_unknown();
  return o;
}

SensorNodeOptions load_sensor_node_options(const std::filesystem::path& file) {
  return parse_sensor_node_options(config::read_config_text(file), file.string(),
                                   file.parent_path());
}

}  // namespace sensornet::sensor_node

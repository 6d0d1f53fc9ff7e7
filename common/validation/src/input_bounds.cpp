#include "sensornet/validation/input_bounds.hpp"

#include <stdexcept>
#include <string>

#include "sensornet/config/checks.hpp"

namespace sensornet::validation {

void InputBounds::validate() const {
  const auto need = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("InputBounds.") + field + ": " + what);
  };
  need(min_resolution > 0.0, "min_resolution", "must be > 0");
  need(max_resolution >= min_resolution, "max_resolution", "must be >= min_resolution");
  need(world_extent > 0.0, "world_extent", "must be > 0");
  need(max_map_cells > 0, "max_map_cells", "must be > 0");
  need(max_beams > 0, "max_beams", "must be > 0");
  need(max_range > 0.0, "max_range", "must be > 0");
  need(max_scan_duration > 0.0, "max_scan_duration", "must be > 0");
  need(max_speed > 0.0, "max_speed", "must be > 0");
  need(max_turn_rate > 0.0, "max_turn_rate", "must be > 0");
  need(odometry_stamp_jitter >= 0.0, "odometry_stamp_jitter", "must be >= 0");
  need(odometry_reset_after > 0.0, "odometry_reset_after", "must be > 0");
  need(max_graph_nodes > 0, "max_graph_nodes", "must be > 0");
}

InputBounds read_input_section(const config::ConfigNode& root, const InputBounds& defaults) {
  const config::ConfigNode n = root["input"];
  InputBounds b = defaults;
  const config::Check<double> positive = config::positive;
  b.min_resolution = n.get("min_resolution", b.min_resolution, positive);
  b.max_resolution = n.get("max_resolution", b.max_resolution, positive);
  b.world_extent = n.get("world_extent", b.world_extent, positive);
  const double cells =
      n.get("max_map_cells", static_cast<double>(b.max_map_cells), config::in_range(1.0, 4e9));
  b.max_map_cells = static_cast<uint64_t>(cells);
  b.max_beams = static_cast<uint32_t>(
      n.get("max_beams", static_cast<int>(b.max_beams), config::int_range(1, 1000000)));
  b.max_range = n.get("max_range", b.max_range, positive);
  b.max_scan_duration = n.get("max_scan_duration", b.max_scan_duration, positive);
  b.max_speed = n.get("max_speed", b.max_speed, positive);
  b.max_turn_rate = n.get("max_turn_rate", b.max_turn_rate, positive);
  b.odometry_stamp_jitter = n.get("odometry_stamp_jitter", b.odometry_stamp_jitter,
                                  config::Check<double>(config::non_negative));
  b.odometry_reset_after = n.get("odometry_reset_after", b.odometry_reset_after, positive);
  // 4e8: ten times as many edges still count in 32 bits (GraphEdge's node ids).
  const double graph_nodes =
      n.get("max_graph_nodes", static_cast<double>(b.max_graph_nodes), config::in_range(1.0, 4e8));
  b.max_graph_nodes = static_cast<uint64_t>(graph_nodes);
  try {
    b.validate();
  } catch (const std::invalid_argument& e) {
    throw n.error("max_resolution", e.what());
  }
  return b;
}

}  // namespace sensornet::validation

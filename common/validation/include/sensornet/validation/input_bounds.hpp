#pragma once
// The physical bounds every input is judged against (message_checks.hpp, odometry_gate.hpp),
// read from a node's `input:` section. The defaults come from the sensors and the robots
// the system is for, not from any one building:
//
//   input:
//     min_resolution: 0.001    # m per cell: no lidar resolves below a millimetre
//     max_resolution: 1.0      # m per cell: a coarser map shows nothing of a building
//     world_extent: 10000      # m: maps and poses lie within +-this of their frame's origin
//     max_map_cells: 100000000 # cells in one map (100 MB): a 500 m square at 5 cm
//     max_beams: 10000         # per scan: the densest 2D lidars give ~3 000 a turn
//     max_range: 1000          # m: a finite reading beyond it is no 2D lidar's
//     max_scan_duration: 1.0   # s from first to last beam: every 2D lidar turns at >= 1 Hz
//     max_speed: 10            # m/s between two odometry samples (no indoor robot is faster)
//     max_turn_rate: 12.57     # rad/s (two turns a second)
//     odometry_stamp_jitter: 0.2  # s: stamps are arrival times; a driver that buffers stamps
//                                 # samples a period apart at once (the Intel log: 0.1 ms)
//     odometry_reset_after: 2.0  # s of self-consistent odometry after a jump: a reset
//     max_graph_nodes: 1000000   # nodes of a robot's pose graph (10 x as many edges): a
//                                # node every 0.2 m is 200 km of path

#include <cstdint>

#include "sensornet/config/config_node.hpp"

namespace sensornet::validation {

struct InputBounds {
  double min_resolution = 0.001;
  double max_resolution = 1.0;
  double world_extent = 10000.0;
  uint64_t max_map_cells = 100'000'000;
  uint32_t max_beams = 10000;
  double max_range = 1000.0;
  double max_scan_duration = 1.0;
  double max_speed = 10.0;
  double max_turn_rate = 12.57;
  double odometry_stamp_jitter = 0.2;
  double odometry_reset_after = 2.0;
  uint64_t max_graph_nodes = 1'000'000;

  // Throws std::invalid_argument naming the field ("InputBounds.max_speed: must be > 0").
  void validate() const;
};

// root["input"], checked; errors name the file and key.
InputBounds read_input_section(const config::ConfigNode& root, const InputBounds& defaults = {});

}  // namespace sensornet::validation

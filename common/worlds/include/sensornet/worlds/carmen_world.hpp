#pragma once
// Ground-truth worlds for simulation, built from a corrected CARMEN log: its real
// scans inserted at their reference poses give a crisp map of a real building.

#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>

#include "sensornet/mapping/log_odds_grid.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/sim/world.hpp"

namespace sensornet::worlds {

struct CarmenWorldOptions {
  double resolution = 0.05;    // m per cell
  double range_cutoff = 20.0;  // m: longer returns are too noisy to make walls of
  double margin = 1.0;         // m of map beyond the farthest wall point
  mapping::LogOddsOptions grid;
  // Called now and then with the fraction of the log read (for progress bars).
  std::function<void(double)> progress;
  // Polled between scans: true stops the run (map_carmen_log throws Stopped). A world of
  // part of a log is no ground truth, so nothing of it is returned.
  std::function<bool()> stop;
};

struct Stopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The log's scans mapped at their poses; trinary cells (0 free, 100 occupied,
// -1 unknown or uncertain). Throws std::runtime_error naming the file on failure.
OccupancyGrid map_carmen_log(const std::filesystem::path& log,
                             const CarmenWorldOptions& options = {});

std::shared_ptr<sim::World> world_from_carmen(const std::filesystem::path& log,
                                              const CarmenWorldOptions& options = {});

}  // namespace sensornet::worlds

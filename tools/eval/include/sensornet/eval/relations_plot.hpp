#pragma once
// Where along the path a trajectory's relation errors lie (Kümmerle et al. 2009's metric):
// the trajectory seen from above, north up, and at the second pose of every relation used
// a dot coloured by its translational error on a log scale, green at `error_low` through
// yellow to red at `error_high` and beyond (the worst drawn last, on top), with a legend.
//
//   const auto ev = evaluate_relations(trajectory, relations);
//   write_relations_plot(trajectory, ev, "errors.png");

#include <filesystem>

#include "sensornet/eval/relations.hpp"
#include "sensornet/eval/trajectory.hpp"

namespace sensornet::eval {

struct RelationsPlotOptions {
  double metres_per_pixel = 0.05;  // > 0; the map_server default resolution
  int margin_px = 40;              // >= 0, around the path (the legend sits in the lower one)
  double error_low = 0.01;         // m: green at and below
  double error_high = 1.0;         // m: red at and above; > error_low
};

// The colour of a translational error (BGR), as drawn.
struct Bgr {
  unsigned char b = 0, g = 0, r = 0;
};
Bgr error_colour(double error, const RelationsPlotOptions& options = {});

// Throws std::invalid_argument for bad options or an empty trajectory, std::runtime_error
// naming the file if it cannot be written.
void write_relations_plot(const Trajectory& trajectory, const RelationsEvaluation& evaluation,
                          const std::filesystem::path& png,
                          const RelationsPlotOptions& options = {});

}  // namespace sensornet::eval

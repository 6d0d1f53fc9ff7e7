#pragma once
// Sub-cell refinement of a registration on a smooth likelihood field of the robot map's
// wall surfaces: the correlative matching of E. Olson ("Real-time correlative scan
// matching", ICRA 2009) continued below the map's cell size, on a shrinking lattice of
// poses around the start, with the field interpolated bilinearly between its nodes (as
// Hess et al. 2016 interpolate their probability grid for the final fit).
//
// Why after ICP: point-to-line ICP against a map's cells trusts the normals of a jagged
// 5 cm wall outline and every correspondence within its distance, so clutter a sensor sees
// and the map shows differently can pull it a few centimetres and a degree or more off
// (measured on the Intel lab). The field saturates: a point far from every wall adds
// nothing wherever it goes, so what it cannot explain cannot pull.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sensornet/messages/common.hpp"

namespace sensornet::fusion {

struct FieldRefinementOptions {
  double node_spacing = 0.025;  // m between field nodes
  double sigma = 0.04;          // m: Gaussian spread of a wall in the field
  // Lattice stages, each centred on the best pose of the one before: half-widths in steps.
  struct Stage {
    double step_xy;     // m
    double step_theta;  // rad
    int half;           // steps either side
  };
  // 343 + 125 + 125 poses cover +-3 cm / +-0.6 deg to 1.5 mm / 0.03 deg (the global match
  // is within half a 5 cm cell and a fraction of a degree, and ICP closer).
  std::vector<Stage> stages = {{0.01, 0.002, 3}, {0.004, 0.0008, 2}, {0.0015, 0.0003, 2}};
  // Every this many-th point is scored (1 = all): a scan's beams are 1-2 cm apart at the
  // ranges that matter, far denser than the field's detail, and half the points halve the
  // cost. A stride keeps the scan's own weighting (near walls, which are the most accurate,
  // have the most points); centroids per cell instead weighed far, noisy walls up and cost
  // accuracy in the rooms scenario (mean 28.9 -> 34.0 mm).
  int stride = 2;
  void validate() const;
};

class LikelihoodField {
 public:
  LikelihoodField(const std::vector<Point2D>& walls, const FieldRefinementOptions& options = {});
  // Bilinear between nodes; 0 outside.
  double at(double x, double y) const;
  double score(const std::vector<Point2D>& points, const Pose2D& pose) const;  // mean
  bool empty() const { return width_ == 0; }

 private:
  double spacing_ = 0.0, inv_ = 0.0;
  Point2D origin_;
  long width_ = 0, height_ = 0;
  std::vector<float> values_;
};

struct FieldRefinement {
  Pose2D pose;
  double score = 0.0;  // mean field value at the pose, 0..1
};

FieldRefinement refine_on_field(const LikelihoodField& field, const std::vector<Point2D>& points,
                                const Pose2D& start, const FieldRefinementOptions& options = {});

}  // namespace sensornet::fusion

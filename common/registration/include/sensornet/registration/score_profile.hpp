#pragma once
// How firmly a match pins a pose along one direction: the correlative score (the mean
// likelihood of GlobalSearcher's fine stage) sampled along a line of translations through
// the pose, heading fixed. A room gives a peak about one blur wide; a corridor a ridge
// along its axis; a row of doors a comb. ICP's normal equations (J^T W J) are blind to the
// difference: the tilt of normals fitted to a rasterised wall alone makes a bare corridor
// look constrained along its axis, so the profile is read where the normal equations are
// weakest (E. Olson, "Real-time correlative scan matching", ICRA 2009, for reading the
// score surface as the match's uncertainty; Censi 2007 for what J^T W J misses).

#include <array>
#include <cstddef>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/registration/global_search.hpp"

namespace sensornet::registration {

struct ScoreProfile {
  // offsets[i] (m along the unit direction from the pose) and the mean likelihood there
  // (0..1); offsets run from -half_range to +half_range in steps of the grid's resolution,
  // so offsets[centre()] == 0.
  std::vector<double> offsets;
  std::vector<double> scores;
  std::size_t centre() const { return offsets.size() / 2; }
};

// `points` in the frame of `pose` (sensor frame; pose = grid_T_sensor). `direction` need
// not be unit length but must not be zero; half_range >= 0. Throws std::invalid_argument
// otherwise.
ScoreProfile score_profile(const PrecomputationGrids& grid, const std::vector<Point2D>& points,
                           const Pose2D& pose, const Point2D& direction, double half_range);

// The farthest |offset| whose score reaches `ratio` (0..1] of the score at offset 0: the
// stretch along the direction over which the match cannot tell solutions apart. 0 when
// the peak is sharper than a step.
double ambiguous_extent(const ScoreProfile& profile, double ratio);

// The unit translation direction that a point-to-line ICP constrains least: the
// eigenvector of the smallest eigenvalue of the x/y block of its normal matrix
// (IcpResult::normal_matrix, row-major x, y, theta). (1, 0) for a matrix with no x/y
// information.
Point2D weakest_translation(const std::array<double, 9>& normal_matrix);

}  // namespace sensornet::registration

#pragma once
// A building recorded only as a raw CARMEN log (real odometry) becomes a simulation world
// once robot_node has mapped it: the log's scans at robot_node's optimised poses, written
// as a corrected CARMEN log, are what worlds::map_carmen_log builds a world from and what
// a scenario's `trajectory: carmen` drives the robot along. (Kümmerle et al. 2009's FR079
// log has no corrected version; this is how issue 13 gets its building.)
//
// Each FLASER line holds the laser's pose (robot pose x mounting) where a corrected log
// holds its reference pose, and the robot pose where a raw log holds odometry, so the
// mounting stays readable from the file (robot_node's carmen_input.hpp, rule 3).

#include <cstddef>
#include <filesystem>
#include <vector>

#include "sensornet/eval/trajectory.hpp"
#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/messages/common.hpp"

namespace sensornet::worlds {

struct CorrectedLogStats {
  std::size_t scans = 0;         // FLASER lines written
  std::size_t without_pose = 0;  // scans of the log with no trajectory pose at their stamp
};

// `trajectory`: one robot pose per scan at the scan's stamp (robot_node's trajectory.txt);
// a scan is matched to the pose within `stamp_tolerance` s of its stamp, else left out
// and counted. Writes gzip when `out` ends in .gz. Throws std::runtime_error naming the
// file when it cannot be written, or when no scan has a pose.
CorrectedLogStats write_corrected_log(const logs::ScanLog& log, const eval::Trajectory& trajectory,
                                      const Pose2D& mounting, const std::filesystem::path& out,
                                      double stamp_tolerance = 5e-4);

}  // namespace sensornet::worlds

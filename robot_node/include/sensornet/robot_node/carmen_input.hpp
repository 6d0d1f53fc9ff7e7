#pragma once
// What robot_node's offline run feeds FastSLAM from a CARMEN log: each scan with the
// robot's odometry pose at the scan's own time, and the laser's pose on the robot.
//
// Real logs (the Kümmerle et al. 2009 benchmark's Intel and FR079) record ODOM and
// FLASER at their own rates; the odometry triple inside a FLASER line is only the last
// ODOM before it (stale by up to one odometry period, ~5 cm at 0.5 m/s and 10 Hz).
// When ODOM lines with increasing timestamps cover a scan, the pose is interpolated at
// the scan's timestamp; otherwise (FLASER-only logs, scans outside the ODOM span,
// unusable ODOM stamps) the FLASER line's own odometry is used.
//
// The laser's mounting (lidar pose in the robot frame), in order of precedence:
//   1. a non-zero `slam.scan.mounting` in the configuration;
//   2. PARAM robot_frontlaser_offset (forward, m), robot_frontlaser_side_offset (left, m),
//      robot_frontlaser_angular_offset (rad), as CARMEN's robot module defines them;
//   3. the FLASER lines' laser pose seen from their odometry pose, when that is one rigid
//      offset for the whole log (within 1 mm and 1 mrad; under 1 m): a CARMEN robot
//      module writes the laser pose as odometry x mounting;
//   4. none (the two triples are unrelated, e.g. corrected logs hold reference poses).
//
// Odometry that loses the direction of travel. Some robots integrate the wheels' speed
// without its sign: the ODOM pose moves forward while the same lines' translational
// velocity `tv` says the robot backs up (the raw Freiburg 079 log: all 506 reversing
// ODOM steps, each ~0.1 m per scan the wrong way, which no scan matcher with a motion
// prior can absorb). A step is contradicted when the mean `tv` of its two lines and its
// forward displacement have opposite signs. When contradicted steps are the minority of
// the steps where both are non-zero (so a log whose `tv` is signed the other way round
// is left alone), each contradicted step's translation is reversed: for motion along an
// arc, (dx, dy, dtheta) backwards is (-dx, -dy, dtheta). The velocity is the encoders'
// direct reading; the pose is what was integrated from it.
//
// Non-finite odometry (NaN, inf) would make every later pose NaN: ODOM lines with a
// non-finite pose, velocity or stamp are left out, and a scan whose own odometry is
// non-finite takes the previous scan's (the scan matcher finds the motion from there).
// ODOM lines whose step no robot can make (InputBounds: a glitch to 10 km) are left out
// too; a jump that persists is a reset, re-anchored on the last good pose
// (validation::OdometryGate).

#include <cstdint>
#include <string>
#include <vector>

#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/messages/common.hpp"
#include "sensornet/validation/input_bounds.hpp"

namespace sensornet::robot_node {

struct CarmenInput {
  std::vector<Pose2D> odometry;     // per scan of the log, the robot's odometry at its time
  Pose2D mounting;                  // the laser's pose in the robot frame
  std::string mounting_source;      // "config", "PARAM", "FLASER poses", "none"
  uint64_t interpolated = 0;        // scans placed by interpolating ODOM lines
  uint64_t from_scan_line = 0;      // scans placed by their own line's odometry
  uint64_t steps_reversed = 0;      // ODOM steps whose translation was turned round (above)
  uint64_t steps_agreeing = 0;      // ODOM steps whose velocity and motion agree in sign
  uint64_t steps_contradicted = 0;  // ... disagree (reversed when a minority)
  // Non-finite readings: ODOM lines left out; scans whose own odometry (used when no ODOM
  // covers them) was replaced by the previous scan's.
  uint64_t odometry_lines_rejected = 0;
  uint64_t scan_odometry_rejected = 0;
  uint64_t odometry_steps_rejected = 0;  // ODOM lines left out: a step no robot can make
  uint64_t odometry_resets = 0;          // ... or, persisting, re-anchored
  double odometry_worst_step = 0.0;      // the largest share of the gate's bound a step used
  uint64_t first_rejected_line = 0;      // 1-based line of the first of any, 0: none
};

// `configured`: slam.scan.mounting (all zero: not set).
// `bounds`: what a step of odometry may be.
CarmenInput prepare_carmen_input(const logs::ScanLog& log, const Pose2D& configured,
                                 const validation::InputBounds& bounds = {});

}  // namespace sensornet::robot_node

#pragma once
// fusion_server's persisted state, in generations, so that no single damaged or half-written
// file costs more than what it holds. A restarted server resumes from it: locked sensors are
// published and joined before they are heard from again.
//
//   DIR/state.yaml              the current generation: format, generation: N, one entry
//                               per sensor (state, pose, covariance, scores, lock time, guess,
//                               map: maps/gen-N/<stem>.yaml)
//   DIR/maps/gen-N/<stem>.yaml  + .pgm: the map each sensor is joined with (ROS map_server
//                               format), written once per generation, never rewritten;
//                               <stem>: the id in [A-Za-z0-9._-] (others as '_'), a stem
//                               taken already numbered -2, -3, ...
//   DIR/state.prev.yaml         the previous generation (what state.yaml was before the
//                               last save), with its maps/gen-M/
//   DIR/damaged-<UTC>/          damaged files moved aside, in the same layout (itself a
//                               state dir: load_state reads what is readable in it)
//
// Saving writes maps/gen-N.tmp/, fsyncs its files and itself, renames it to maps/gen-N,
// then state.yaml.tmp, fsyncs it, copies state.yaml to state.prev.yaml (through a temporary
// and a rename) and renames state.yaml.tmp over state.yaml, fsyncing the directory after
// each rename. So at every instant state.yaml or state.prev.yaml is a whole generation
// whose maps exist; a crash leaves at most *.tmp files and a maps/gen-N no file names yet.
// Each save removes those, and every maps/gen-* but the two generations', so a directory
// holds two generations. A state.yaml without a generation key (written before
// generations) names maps/<stem>.yaml and is read as generation 0.
//
// state.yaml ends with sensor_count: a file cut short lacks it, and then its last entry (the
// one the cut fell in, which may still parse) counts as damaged.
//
// Loading reads state.yaml; when it is clean, that is all. Otherwise (a damaged entry, a
// damaged or missing file) it also reads state.prev.yaml, and each sensor comes from the
// newest generation with a readable entry for it (a previous entry is at most one save
// period older; losing the sensor's lock would cost much more). A damaged entry (a bad or
// non-finite pose, guess or covariance, an unknown state, a missing or unreadable map)
// costs that sensor only; a damaged file (not YAML, empty, another format) costs the
// generation. Every damaged generation read is moved to DIR/damaged-<UTC>/ (with its maps,
// unless the other, clean file names the same generation) before load_state returns, so no
// later save can replace it; saves never touch damaged-*/.

#include <filesystem>
#include <string>
#include <vector>

#include "sensornet/fusion/fusion_core.hpp"

namespace sensornet::fusion {

struct LoadedState {
  std::vector<FusionCore::Persisted> sensors;
  // One line per loss, naming the file and the entry ("DIR/state.yaml: sensors[2] (s3).pose:
  // not finite (s3 taken from DIR/state.prev.yaml)"); empty for a clean (or no) state.
  std::vector<std::string> problems;
  // Where the damaged files were moved; empty when nothing was.
  std::filesystem::path set_aside;
};

// A state.yaml or state.prev.yaml that does not read as a state file is moved aside first,
// not replaced. Throws std::runtime_error naming the file for any failed write, flush, fsync,
// rename or removal; state.yaml and state.prev.yaml are then still whole.
void save_state(const std::filesystem::path& dir,
                const std::vector<FusionCore::Persisted>& sensors);
// Empty (no problems) when DIR holds no state. Damage is never thrown: it is in problems,
// and so is a damaged generation that could not be moved aside.
LoadedState load_state(const std::filesystem::path& dir);

}  // namespace sensornet::fusion

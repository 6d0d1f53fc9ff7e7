#include <stdexcept>
#include <string>

#include "sensornet/logs/carmen_reader.hpp"
#include "sensornet/robot_sim/simulated_robot.hpp"

namespace sensornet::robot_sim {

std::vector<TimedPose2D> load_carmen_trajectory(const std::filesystem::path& log,
                                                const CarmenTrajectoryOptions& options,
                                                CarmenTrajectoryStats* stats) {
  if (options.unordered == UnorderedStamps::kByIndex && !(options.index_period > 0.0)) {
    throw std::invalid_argument("CarmenTrajectoryOptions.index_period: must be > 0");
  }
  logs::ReaderOptions ro;
  ro.read_odometry = false;
  logs::CarmenReader reader(log, ro);
  CarmenTrajectoryStats st;
  std::vector<TimedPose2D> all;  // every FLASER line
  bool ordered = true;
  while (auto rec = reader.next_scan()) {
    if (rec->type != "FLASER") continue;
    const Time stamp = Time::from_seconds(rec->timestamp);
    if (ordered && !all.empty() && stamp <= all.back().stamp) {
      ordered = false;
      st.first_unordered = all.size();
    }
    all.push_back({stamp, rec->pose});
  }
  if (!reader.stats().stream_error.empty()) {
    throw std::runtime_error(log.string() + ": " + reader.stats().stream_error);
  }
  st.flaser = all.size();
  std::vector<TimedPose2D> poses;
  if (ordered) {
    poses = std::move(all);
  } else {
    switch (options.unordered) {
      case UnorderedStamps::kError:
        throw std::runtime_error(log.string() +
                                 ": FLASER timestamps do not increase strictly (scan " +
                                 std::to_string(st.first_unordered) + ")");
      case UnorderedStamps::kSkip:
        for (const auto& p : all) {
          if (!poses.empty() && p.stamp <= poses.back().stamp) {
            ++st.skipped;
            continue;
          }
          poses.push_back(p);
        }
        break;
      case UnorderedStamps::kByIndex:
        poses = std::move(all);
        for (std::size_t k = 0; k < poses.size(); ++k) {
          poses[k].stamp = Time::from_seconds(static_cast<double>(k) * options.index_period);
        }
        st.restamped = true;
        break;
    }
  }
  if (stats) *stats = st;
  if (poses.size() < 2) {
    throw std::runtime_error(log.string() +
                             ": fewer than two FLASER poses with increasing timestamps (" +
                             std::to_string(st.flaser) + " lines, " + std::to_string(st.skipped) +
                             " skipped for their timestamps); stamp them by index instead");
  }
  return poses;
}

}  // namespace sensornet::robot_sim

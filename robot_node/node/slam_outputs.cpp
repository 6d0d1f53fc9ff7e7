#include "slam_outputs.hpp"

#include <fmt/format.h>
#include <fstream>

#include <stdexcept>

#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mapping/map_render.hpp"

namespace sensornet::robot_node {

void write_slam_outputs(const std::filesystem::path& out_dir, const slam::FastSlam& slam,
                        const std::string& map_id) {
  std::filesystem::create_directories(out_dir);
  {
    std::ofstream traj(out_dir / "trajectory.txt");
    // Stamps to the microsecond whatever their size (Unix times need 16 digits), poses
    // to 0.1 um and 1 urad.
    for (const auto& p : slam.trajectory()) {
      traj << fmt::format("{:.6f} {:.7f} {:.7f} {:.7f}\n", p.stamp.seconds(), p.pose.x, p.pose.y,
                          p.pose.theta);
    }
    traj.close();
    if (!traj) throw std::runtime_error("cannot write " + (out_dir / "trajectory.txt").string());
  }
  OccupancyGrid map = slam.map();
  map.map_id = map_id;
  map.header.frame_id = "map";
  mapping::save_map(map, out_dir / "map.yaml");
  mapping::render_map_png(map, out_dir / "map.png");
}

void add_slam_stats(nlohmann::json& j, const slam::FastSlam& slam) {
  const slam::FastSlamStats& stats = slam.stats();
  j["scans"] = stats.scans;
  j["steps"] = stats.steps;
  j["resamplings"] = stats.resamplings;
  j["match_failures"] = stats.match_failures;
  j["tracked"] = stats.tracked;
  j["tracking_failures"] = stats.tracking_failures;
  j["match_evaluations"] = stats.match_evaluations;
  j["last_neff"] = stats.last_neff;
  j["mean_match_score"] = stats.mean_match_score;
  j["distinct_tiles"] = slam.distinct_tiles();
}

}  // namespace sensornet::robot_node

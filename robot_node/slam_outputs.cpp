#include "slam_outputs.hpp"

#include <fstream>
#include <iomanip>

#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mapping/map_render.hpp"

namespace sensornet::robot_node {

void write_slam_outputs(const std::filesystem::path& out_dir, const slam::FastSlam& slam,
                        const std::string& map_id) {
  std::filesystem::create_directories(out_dir);
  {
    std::ofstream traj(out_dir / "trajectory.txt");
    traj << std::setprecision(9);
    for (const auto& p : slam.trajectory()) {
      traj << p.stamp.seconds() << ' ' << p.pose.x << ' ' << p.pose.y << ' ' << p.pose.theta
           << '\n';
    }
  }
  OccupancyGrid map = slam.map();
  map.map_id = map_id;
  map.header.frame_id = "map";
  mapping::save_map(map, out_dir / "map.yaml");
  mapping::render_map_png(map, out_dir / "map.png");
}

}  // namespace sensornet::robot_node

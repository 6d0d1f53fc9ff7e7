// robot_node's input path (RobotCore, robot_node/robot_core.hpp) on a sequence of well-formed
// messages with arbitrary contents (fuzz_messages.hpp): each step takes a byte choosing the
// kind (odometry, a scan, a sensor's estimate or map, a tick), advances the clock by 0..2 s and
// feeds it. FastSLAM with 2 particles on 1 thread; the first byte picks the back end (on or
// off) and the sensor maps (used or not). Nothing may throw, crash, hang or grow without bound.

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_messages.hpp"
#include "sensornet/robot_node/robot_core.hpp"

namespace robot_node = sensornet::robot_node;
using sensornet::fuzz::Bytes;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sensornet::fuzz::quiet_logs();
  Bytes in(data, size);
  const uint8_t setup = in.byte();
  robot_node::RobotNodeOptions options;
  options.slam.particles = 2;
  options.slam.threads = 1;
  options.backend.enabled = (setup & 1) != 0;
  options.slam.use_sensor_maps = (setup & 2) != 0;
  double now = 0.0;
  robot_node::RobotCore core(options, "fuzz", now);
  const std::vector<std::string> robots = {options.live.robot_id, "other"};
  const std::vector<std::string> sensors = {"s1", "s2"};
  sensornet::Pose2D at;  // where the last odometry put the robot

  for (int steps = 0; !in.empty() && steps < 96; ++steps) {
    const uint8_t kind = in.byte();
    now += static_cast<double>(in.byte()) / 128.0;
    switch (kind % 8) {
      case 0:
      case 1:
      case 2: {
        const sensornet::Odometry o =
            sensornet::fuzz::odometry(in, sensornet::fuzz::pick_id(in, robots), now, at);
        at = o.pose.pose;
        core.on_odometry(o);
        break;
      }
      case 3:
      case 4: core.on_scan(sensornet::fuzz::scan(in, options.live.robot_id, now)); break;
      case 5:
        core.on_sensor_estimate(
            sensornet::fuzz::estimate(in, sensornet::fuzz::pick_id(in, sensors), now));
        break;
      case 6:
        core.on_sensor_map(sensornet::fuzz::grid(in, sensornet::fuzz::pick_id(in, sensors), now));
        break;
      default:
        (void)core.tick(now, sensornet::Time::from_seconds(now), in.in_range<std::size_t>(1, 8));
        break;
    }
  }
  (void)core.finish(now, sensornet::Time::from_seconds(now));
  return 0;
}

// fusion_server's input path (FusionDriver, fusion_server/fusion_driver.hpp) on a sequence of
// well-formed messages with arbitrary contents (fuzz_messages.hpp): each step takes a byte
// choosing the kind (a sensor's local map, scan, motion event or status, the robot's map, a
// tick), advances the clock by 0..2 s and feeds it. Every input must be taken or rejected and
// counted; nothing may throw, crash, hang or grow without bound. No state or output folder:
// nothing is written.

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_messages.hpp"
#include "sensornet/fusion_server/fusion_driver.hpp"

namespace fusion_server = sensornet::fusion_server;
using sensornet::fuzz::Bytes;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sensornet::fuzz::quiet_logs();
  Bytes in(data, size);
  fusion_server::FusionServerOptions options;
  options.server.step_rate_hz = 1.0 + in.byte() % 8;
  fusion_server::DriverSetup setup;
  setup.vendor = "fuzz";
  setup.resume = false;
  setup.save_periodically = false;
  double now = 1000.0;
  fusion_server::FusionDriver driver(options, setup, now);
  const std::vector<std::string> sensors = {"s1", "s2", "robot", ""};
  const std::string& robot = options.server.robot_id;

  for (int steps = 0; !in.empty() && steps < 64; ++steps) {
    const uint8_t kind = in.byte();
    now += static_cast<double>(in.byte()) / 128.0;
    switch (kind % 8) {
      case 0:
      case 1: {
        const std::string id = sensornet::fuzz::pick_id(in, sensors);
        driver.on_local_map(sensornet::fuzz::grid(in, id, now), now);
        break;
      }
      case 2:
        driver.on_scan(sensornet::fuzz::scan(in, sensornet::fuzz::pick_id(in, sensors), now), now);
        break;
      case 3:
        driver.on_motion(sensornet::fuzz::motion(in, sensornet::fuzz::pick_id(in, sensors), now),
                         now);
        break;
      case 4:
        driver.on_status(sensornet::fuzz::status(in, sensornet::fuzz::pick_id(in, sensors), now),
                         now);
        break;
      case 5:
        driver.on_robot_map(sensornet::fuzz::grid(in, in.byte() < 240 ? robot : "s1", now), now);
        break;
      default: {
        if (in.boolean()) now = std::max(now, driver.next_due());  // as a recording's clock does
        (void)driver.tick(now, sensornet::Time::from_seconds(now));
        break;
      }
    }
  }
  (void)driver.finish(now, sensornet::Time::from_seconds(now));
  return 0;
}

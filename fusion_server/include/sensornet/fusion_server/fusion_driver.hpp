#pragma once
// fusion_server's logic around FusionCore, without DDS: every input checked (validation/:
// a malformed one is counted per reason and logged, never passed on), registrations stepped at
// server.step_rate_hz and on each new robot map, the global map at most at
// server.global_map_rate_hz and the status at server.status_rate_hz, all on the caller's clock. The
// live node (DDS, the steady clock) and the run over recordings (MCAP, log time) both drive this
// one class, so the two cannot drift apart.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/fusion/fusion_core.hpp"
#include "sensornet/fusion/map_joining.hpp"
#include "sensornet/fusion_server/fusion_server_options.hpp"
#include "sensornet/validation/message_checks.hpp"
#include "sensornet/validation/rejection_log.hpp"

namespace sensornet::fusion_server {

// What is due for publishing.
struct FusionOutputs {
  std::vector<SensorPoseEstimate> estimates;  // those whose state or pose changed
  std::optional<OccupancyGrid> global_map;
  std::optional<NodeStatus> status;
};

struct DriverSetup {
  std::string vendor;  // what the status names as the transport
  // Restore a state found in server.state_dir: what is readable of it; each loss is logged,
  // counted in state_problems and named in last_error, and the damaged files are moved
  // aside (fusion_state_store.hpp) before any save.
  bool resume = true;
  // The state (server.state_dir) and the map files (server.output_dir) at most every
  // server.save_period_s while running, when something changed; always at finish().
  bool save_periodically = true;
  // The joint solve (fusion.joining) on a thread of its own, its result taken at a later
  // global map, so that the loop goes on reading and registering for the seconds it takes
  // (live); off, it runs inside tick(), where a run over a recording needs it to be the same
  // every time. finish() waits for one still running either way.
  bool join_in_background = false;
};

class FusionDriver {
 public:
  // `now`: the caller's clock (s) at start.
  FusionDriver(const FusionServerOptions& options, DriverSetup setup, double now);

  // `publisher`: the sending participant (dds::SampleInfo::publisher; 0 unknown, as in
  // recordings). Under one id, data from a second publisher while the first is heard from
  // (server.publisher_timeout_s) is a contradiction: rejected (sensor.two_publishers),
  // logged, and told in the sensor's estimate.
  void on_local_map(const OccupancyGrid& map, double now, uint64_t publisher = 0);
  void on_scan(const LaserScan& scan, double now, uint64_t publisher = 0);
  void on_motion(const MotionEvent& event, double now, uint64_t publisher = 0);
  void on_status(const NodeStatus& status, double now, uint64_t publisher = 0);     // sensors'
  void on_robot_map(const OccupancyGrid& map, double now, uint64_t publisher = 0);  // robot_id's
  // robot_node's back end (fusion.joining): its pose graph and its finished submaps
  // ("<robot_id>/submap/<node>"). With joining on, the global map is made of the submaps at
  // the graph's poses solved with the locked sensors in it, and those sensors' estimates
  // carry their poses out of that solve (fusion/map_joining.hpp).
  void on_robot_graph(const RobotGraph& graph, double now, uint64_t publisher = 0);
  void on_robot_submap(const OccupancyGrid& submap, double now, uint64_t publisher = 0);

  // Steps, the global map, the files and the status when due, stamped `stamp`.
  FusionOutputs tick(double now, const Time& stamp);
  // One last step, the global map if it changed, the status, the files (at the end of a run).
  FusionOutputs finish(double now, const Time& stamp);
  // When tick() next has something to do: a clock driven by events (a recording's log time)
  // ticks there too, as the live loop would between messages.
  double next_due() const;

  const fusion::FusionCore& core() const { return core_; }
  const fusion::MapJoining& joining() const { return joining_; }
  // The sensors placed by the last joint solve (their estimates carry these poses).
  const std::map<std::string, Pose2D>& joint_poses() const { return joint_poses_; }
  // A locked sensor's estimate at its joint pose, if it has one (else unchanged): what the
  // live node publishes and a run over recordings writes.
  void place_jointly(SensorPoseEstimate& e) const;
  uint64_t rejected_inputs() const { return rejections_.total(); }
  const validation::RejectionLog& rejections() const { return rejections_; }
  // What resuming could not restore (a damaged entry or file each).
  uint64_t state_problems() const { return state_problems_; }
  // Why the last save failed; empty when it succeeded (a live node carries on and says so in
  // its status, an offline run has failed).
  const std::string& save_error() const { return save_error_; }

 private:
  void resume(double now);
  void step(double now, const Time& stamp, FusionOutputs& out);
  void log_attempts() const;
  void global_map(double now, const Time& stamp, FusionOutputs& out, bool wait = false);
  // The global map as it is published and saved: the joined submaps when a joint solve
  // gave them, else the robot's map, with the locked sensors' maps.
  std::optional<OccupancyGrid> make_global_map(double now) const;
  // The locked sensors with an estimate and a map, by id: what the joint solve takes and
  // the joined global map shows.
  std::vector<fusion::JointSensor> locked_sensors() const;
  // The joint solve when due (started in the background, or run now), or the result of the
  // one running (`wait`: now, not later); true when it gave a new robot map.
  bool join(double now, const Time& stamp, FusionOutputs& out, bool wait);
  void status(double now, const Time& stamp, FusionOutputs& out);
  void save(double now);
  // Passes the input on to `f` unless `rejected`; either a rejection or an exception from
  // `f` is counted (rejections_) and becomes last_error.
  void guarded(const char* kind, const std::string& from,
               const std::optional<validation::Rejection>& rejected,
               const std::function<void()>& f);
  void reject(const char* kind, const std::string& from, const validation::Rejection& rejection);
  std::optional<validation::Rejection> named_as_robot(const std::string& id) const;
  // The first publisher heard under `id` holds it until silent for publisher_timeout_s.
  std::optional<validation::Rejection> claim(const std::string& id, uint64_t publisher, double now,
                                             bool sensor);
  struct Claim {
    uint64_t publisher = 0;
    double last_heard = 0.0;
  };
  std::map<std::string, Claim> claims_;        // sensor id ->
  std::map<std::string, Claim> robot_claims_;  // robot id -> (apart: no sensor can hold it)

  FusionServerOptions options_;
  DriverSetup setup_;
  fusion::FusionCore core_;
  fusion::MapJoining joining_;
  std::optional<OccupancyGrid> joined_robot_map_;  // the submaps at the last solve's poses
  std::map<std::string, Pose2D> joint_poses_;
  std::map<std::string, std::size_t> joint_edges_;
  uint64_t robot_graphs_ = 0, robot_submaps_ = 0;
  double started_;
  double next_step_, next_map_, next_status_, next_save_;
  int64_t robot_map_stamp_ns_ = 0;  // the newest robot map's header stamp
  uint64_t robot_maps_ = 0, global_maps_ = 0, estimates_published_ = 0;
  validation::RejectionLog rejections_;
  uint64_t state_problems_ = 0;
  uint64_t map_version_published_ = 0;
  uint64_t stepped_robot_version_ = 0;  // the robot map the last step saw
  bool state_dirty_ = false;
  bool holding_back_ = false;  // the last robot map was held back (contradicting_maps)
  std::string last_error_;
  std::string save_error_;
};

}  // namespace sensornet::fusion_server

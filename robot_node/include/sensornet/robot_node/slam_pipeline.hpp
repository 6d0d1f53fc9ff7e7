#pragma once
// robot_node's SLAM: the grid FastSLAM front end (robot_node/slam) and, behind it, the
// submap pose graph with loop closure (robot_node/backend). The live node, the run over
// recordings and the offline run over CARMEN logs all use this one class, so the three
// give the same answers for the same scans. No DDS.
//
// With the back end on, what robot_node publishes and writes (pose, path, map) is the back
// end's: its chain of scans (from the odometry or the front end's motions, see
// BackendInput, each refined against its submaps), re-anchored by every optimisation. Both live in
// the frame of the robot's odometry at its first scan (the front end starts its particles at that
// pose; the back end's first node is put there), so a simulated robot's map is in its world's frame
// either way.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "sensornet/backend/submap_backend.hpp"
#include "sensornet/messages/laser_scan.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/robot_node/robot_node_options.hpp"
#include "sensornet/slam/fastslam.hpp"

namespace sensornet::robot_node {

class SlamPipeline {
 public:
  SlamPipeline(const slam::FastSlamOptions& front, const BackendSection& back);
  ~SlamPipeline();

  void add_scan(const LaserScan& scan, const Pose2D& odometry,
                const std::function<Pose2D(double)>& odometry_at = {});
  // Ends the run: the back end's final optimisation. Idempotent; nothing may be added after.
  void finish();

  Pose2D pose() const;  // the latest scan's pose
  std::vector<TimedPose2D> trajectory() const;
  OccupancyGrid map() const;
  // The map a running node publishes (the back end's live_map(): a solve's re-rendering
  // deferred until a tenth more scans came); map() at the end.
  OccupancyGrid live_map() const;
  // Grows whenever the published answer changes as a whole (a filter step, an applied
  // optimisation): the live node republishes the path and the map then.
  uint64_t revision() const;
  // The front end's figures, `scans` counting every scan given to the pipeline (also when
  // the front end is not run).
  slam::FastSlamStats stats() const;

  void set_sensor_evidence(std::shared_ptr<const slam::SensorEvidence> evidence) {
    front_.set_sensor_evidence(std::move(evidence));
  }

  // The particle filter; with the back end on its odometry and run_front_end off it is not
  // run (its stats stay at zero).
  const slam::FastSlam& front_end() const { return front_; }
  bool front_end_running() const { return run_front_end_; }
  const backend::SubmapBackend* back_end() const { return back_.get(); }

 private:
  slam::FastSlam front_;
  std::unique_ptr<backend::SubmapBackend> back_;
  std::size_t last_optimizations_ = 0;
  std::size_t last_submaps_ = 0;
  std::size_t last_nodes_ = 0;
  BackendInput input_;
  bool run_front_end_;
  slam::PreprocessOptions preprocess_;
  Pose2D prev_odometry_, odometry_;  // of the previous and the latest scan
  uint64_t revision_ = 0;
  uint64_t scans_ = 0;
};

}  // namespace sensornet::robot_node

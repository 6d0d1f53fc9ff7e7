#pragma once
// One submap (Hess 2016, section IV): a window of consecutive scans in the frame of its
// first scan, as they were inserted. While active it collects the scans' returns as points
// (one per grid cell: the ICP target of the local matching); once finished it is rasterised
// into a log-odds grid and its branch-and-bound search pyramids are precomputed, once.

#include <cstdint>
#include <memory>
#include <unordered_set>
#include <vector>

#include "sensornet/backend/submap_backend.hpp"
#include "sensornet/mapping/log_odds_grid.hpp"
#include "sensornet/pose_graph/pose_graph.hpp"
#include "sensornet/registration/global_search.hpp"
#include "sensornet/registration/icp.hpp"

namespace sensornet::backend {

struct Submap {
  pose_graph::NodeId node = 0;
  double start_travel = 0.0;       // path length at its first scan
  std::vector<std::size_t> scans;  // indices into the back end's scans
  std::vector<Pose2D> scan_poses;  // robot pose of each in the submap frame, as inserted
  std::vector<Point2D> points;     // returns, submap frame, one per cell
  // `points` prepared for the local matching's ICP while active (dropped when finished:
  // closures are refined against a finished submap a few times, matches run every scan).
  std::unique_ptr<registration::IcpTarget> target;
  Point2D center;  // mean robot position, submap frame
  // Mean over its scans of the variance of their insertion pose (x/y, theta): how far its
  // picture of the world may be bent. A closure against it can be no more precise.
  double variance_xy = 0.0;
  double variance_theta = 0.0;
  bool finished = false;
  // When finished, unless the back end dropped it to bound memory (build_searcher()).
  std::unique_ptr<registration::GlobalSearcher> searcher;
  uint64_t last_search = 0;  // the back end's search clock at its latest use

  // Adds a scan's returns (robot frame) taken at `pose` (submap frame).
  void insert(std::size_t scan, const Pose2D& pose, const std::vector<Point2D>& returns,
              double resolution, double pose_variance_xy, double pose_variance_theta);
  // Builds the grid from the scans (at scan_poses) and the searcher over it.
  void finish(const std::vector<FrontEndScan>& all_scans, const BackendOptions& options);
  // The same searcher again, bit for bit, after it was dropped: only scans and scan_poses,
  // which a finished submap never changes, go into it.
  void build_searcher(const std::vector<FrontEndScan>& all_scans, const BackendOptions& options);
  // The scans' rays (at scan_poses) in a log-odds grid, submap frame: what the searcher
  // searches.
  mapping::LogOddsGrid grid(const std::vector<FrontEndScan>& all_scans,
                            const BackendOptions& options) const;

 private:
  std::unordered_set<int64_t> cells_;
  Point2D position_sum_;
  double variance_xy_sum_ = 0.0;
  double variance_theta_sum_ = 0.0;
};

}  // namespace sensornet::backend

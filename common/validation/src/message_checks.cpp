#include "sensornet/validation/message_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include <fmt/format.h>

namespace sensornet::validation {
namespace {

std::optional<Rejection> reject(std::string reason, std::string detail) {
  return Rejection{std::move(reason), std::move(detail)};
}

bool finite(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

bool within(double v, double extent) { return std::abs(v) <= extent; }

// A stamp's nanoseconds below a second; the CDR decoder takes any uint32.
std::optional<Rejection> check_stamp(const Time& t, const char* kind) {
  if (t.nanosec >= 1'000'000'000U)
    return reject(std::string(kind) + ".stamp",
                  fmt::format("stamp nanoseconds {} not below a second", t.nanosec));
  return std::nullopt;
}

std::optional<Rejection> check_pose(const Pose2D& p, const InputBounds& b, const char* reason) {
  if (!finite(p) || !within(p.x, b.world_extent) || !within(p.y, b.world_extent))
    return reject(reason, fmt::format("pose ({}, {}, {}) not finite or beyond the world extent "
                                      "(+-{} m)",
                                      p.x, p.y, p.theta, b.world_extent));
  return std::nullopt;
}

}  // namespace

std::optional<Rejection> check_map(const OccupancyGrid& m, const InputBounds& b) {
  if (m.map_id.empty()) return reject("map.id", "no map id");
  if (auto r = check_stamp(m.header.stamp, "map")) return r;
  if (!(std::isfinite(m.resolution) && m.resolution >= b.min_resolution &&
        m.resolution <= b.max_resolution))
    return reject("map.resolution", fmt::format("resolution {} m outside [{}, {}]", m.resolution,
                                                b.min_resolution, b.max_resolution));
  if (!finite(m.origin) || !within(m.origin.x, b.world_extent) ||
      !within(m.origin.y, b.world_extent))
    return reject("map.origin",
                  fmt::format("origin ({}, {}, {}) not finite or beyond the world extent (+-{} m)",
                              m.origin.x, m.origin.y, m.origin.theta, b.world_extent));
  const uint64_t cells = uint64_t{m.width} * m.height;
  if (cells == 0 || m.data.size() != cells)
    return reject("map.size", fmt::format("empty or inconsistent grid ({} cells for {} x {})",
                                          m.data.size(), m.width, m.height));
  if (cells > b.max_map_cells)
    return reject("map.size", fmt::format("{} x {} cells, more than max_map_cells ({})", m.width,
                                          m.height, b.max_map_cells));
  // The far corner, whatever the heading: within the extent too, so cell arithmetic on any
  // point of the map stays in metres a double holds to the millimetre.
  const double reach =
      std::hypot(static_cast<double>(m.width), static_cast<double>(m.height)) * m.resolution;
  if (!within(std::abs(m.origin.x) + reach, b.world_extent) ||
      !within(std::abs(m.origin.y) + reach, b.world_extent))
    return reject("map.origin", fmt::format("a {:.1f} m map at ({}, {}) reaches beyond the world "
                                            "extent (+-{} m)",
                                            reach, m.origin.x, m.origin.y, b.world_extent));
  std::size_t bad = 0;
  for (const int8_t v : m.data) bad += (v < -1 || v > 100) ? 1U : 0U;
  if (bad > 0)
    return reject("map.values", fmt::format("{} cells neither -1 (unknown) nor 0..100", bad));
  return std::nullopt;
}

std::optional<Rejection> check_scan(const LaserScan& s, const InputBounds& b) {
  if (s.sensor_id.empty()) return reject("scan.id", "no sensor id");
  if (auto r = check_stamp(s.header.stamp, "scan")) return r;
  const std::size_t n = s.ranges.size();
  if (n == 0 || n > b.max_beams)
    return reject("scan.beams", fmt::format("{} ranges (1..{} expected)", n, b.max_beams));
  constexpr double kTurn = 2.0 * std::numbers::pi;
  if (!std::isfinite(s.angle_min) || !std::isfinite(s.angle_increment) ||
      s.angle_increment == 0.0F || std::abs(double{s.angle_min}) > kTurn ||
      std::abs(double{s.angle_increment}) * static_cast<double>(n - 1) > kTurn + 1e-6)
    return reject("scan.angles",
                  fmt::format("angle_min {} rad, increment {} rad for {} beams: not finite, zero "
                              "or more than a turn",
                              s.angle_min, s.angle_increment, n));
  if (!(s.time_increment >= 0.0F) || !std::isfinite(s.time_increment) || !(s.scan_time >= 0.0F) ||
      !std::isfinite(s.scan_time) ||
      double{s.time_increment} * static_cast<double>(n) > b.max_scan_duration)
    return reject("scan.timing",
                  fmt::format("time_increment {} s, scan_time {} s for {} beams: not finite, "
                              "negative, or the beams take longer than {} s",
                              s.time_increment, s.scan_time, n, b.max_scan_duration));
  if (!(s.range_min >= 0.0F) || std::isnan(s.range_max) || s.range_max < s.range_min)
    return reject("scan.range_limits",
                  fmt::format("range_min {} m, range_max {} m", s.range_min, s.range_max));
  std::size_t nan = 0, negative = 0, far = 0;
  for (const float r : s.ranges) {
    if (std::isnan(r)) {
      ++nan;
    } else if (std::isinf(r)) {
      continue;  // +inf no return, -inf too close
    } else if (r < 0.0F) {
      ++negative;
    } else if (double{r} > b.max_range) {
      ++far;
    }
  }
  if (nan + negative + far > 0)
    return reject("scan.ranges", fmt::format("{} NaN ranges, {} negative, {} finite beyond {} m",
                                             nan, negative, far, b.max_range));
  if (!s.intensities.empty() && s.intensities.size() != n)
    return reject("scan.intensities",
                  fmt::format("{} intensities for {} ranges", s.intensities.size(), n));
  return std::nullopt;
}

std::size_t mark_invalid_beams(LaserScan& s) {
  std::size_t marked = 0;
  for (float& r : s.ranges) {
    if (std::isnan(r) || (std::isfinite(r) && r < 0.0F)) {
      r = -std::numeric_limits<float>::infinity();
      ++marked;
    }
  }
  return marked;
}

std::optional<Rejection> check_odometry(const Odometry& o, const InputBounds& b) {
  if (o.robot_id.empty()) return reject("odometry.id", "no robot id");
  if (auto r = check_stamp(o.header.stamp, "odometry")) return r;
  if (auto r = check_pose(o.pose.pose, b, "odometry.pose")) return r;
  if (!std::isfinite(o.twist.vx) || !std::isfinite(o.twist.vy) || !std::isfinite(o.twist.omega))
    return reject("odometry.twist", fmt::format("twist ({}, {}, {}) not finite", o.twist.vx,
                                                o.twist.vy, o.twist.omega));
  return std::nullopt;
}

std::optional<Rejection> check_estimate(const SensorPoseEstimate& e, const InputBounds& b) {
  if (e.sensor_id.empty()) return reject("estimate.id", "no sensor id");
  if (auto r = check_stamp(e.header.stamp, "estimate")) return r;
  if (auto r = check_pose(e.pose.pose, b, "estimate.pose")) return r;
  const auto unit = [](double v) { return std::isnan(v) || (v >= 0.0 && v <= 1.0); };
  if (!unit(e.fit_score) || !unit(e.overlap))
    return reject("estimate.scores",
                  fmt::format("fit_score {}, overlap {} outside [0, 1]", e.fit_score, e.overlap));
  return std::nullopt;
}

std::optional<Rejection> check_motion(const MotionEvent& m, const InputBounds& b) {
  if (m.sensor_id.empty()) return reject("motion.id", "no sensor id");
  if (auto r = check_stamp(m.header.stamp, "motion")) return r;
  if (m.point_count != m.points.size())
    return reject("motion.points",
                  fmt::format("point_count {} for {} points", m.point_count, m.points.size()));
  const auto ok = [&](const Point2D& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && within(p.x, b.world_extent) &&
           within(p.y, b.world_extent);
  };
  std::size_t bad = 0;
  for (const Point2D& p : m.points) bad += ok(p) ? 0U : 1U;
  if (bad > 0 || !ok(m.region_min) || !ok(m.region_max) || !ok(m.centroid))
    return reject("motion.points",
                  fmt::format("{} points (or the region, the centroid) not finite or beyond the "
                              "world extent",
                              bad));
  return std::nullopt;
}

std::optional<Rejection> check_graph(const RobotGraph& g, const InputBounds& b) {
  if (g.robot_id.empty()) return reject("graph.id", "no robot id");
  if (auto r = check_stamp(g.header.stamp, "graph")) return r;
  // Per node: a scan's consecutive and two submap edges, a few loop closures.
  constexpr uint64_t kEdgesPerNode = 10;
  if (g.nodes.size() > b.max_graph_nodes || g.edges.size() > kEdgesPerNode * b.max_graph_nodes)
    return reject("graph.size",
                  fmt::format("{} nodes, {} edges: more than max_graph_nodes ({}) "
                              "or {} x as many edges",
                              g.nodes.size(), g.edges.size(), b.max_graph_nodes, kEdgesPerNode));
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const Pose2D& p = g.nodes[i].pose;
    if (!finite(p) || !within(p.x, b.world_extent) || !within(p.y, b.world_extent))
      return reject("graph.nodes",
                    fmt::format("node {} at ({}, {}, {}): not finite or beyond the world extent "
                                "(+-{} m)",
                                i, p.x, p.y, p.theta, b.world_extent));
  }
  const std::size_t n = g.nodes.size();
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const GraphEdge& e = g.edges[i];
    if (e.from >= n || e.to >= n || e.from == e.to)
      return reject("graph.edges",
                    fmt::format("edge {}: {} -> {} in a graph of {} nodes", i, e.from, e.to, n));
    if (!finite(e.measured))
      return reject("graph.edges", fmt::format("edge {}: measurement not finite", i));
    double largest = 0.0;
    for (const double v : e.information) {
      if (!std::isfinite(v))
        return reject("graph.information", fmt::format("edge {}: information not finite", i));
      largest = std::max(largest, std::abs(v));
    }
    const auto& m = e.information;
    // Relative, as PoseGraph::add_edge's: a computed matrix's rounding passes.
    const double tolerance = 1e-9 * largest;
    const bool symmetric = std::abs(m[1] - m[3]) <= tolerance &&
                           std::abs(m[2] - m[6]) <= tolerance && std::abs(m[5] - m[7]) <= tolerance;
    if (!symmetric || m[0] < 0.0 || m[4] < 0.0 || m[8] < 0.0)
      return reject("graph.information",
                    fmt::format("edge {}: information not symmetric or with a negative diagonal "
                                "({}, {}, {})",
                                i, m[0], m[4], m[8]));
    if (e.loss > 2 || !std::isfinite(e.loss_scale) || e.loss_scale <= 0.0)
      return reject("graph.loss", fmt::format("edge {}: loss {} with scale {} (0..2, a finite "
                                              "positive scale)",
                                              i, e.loss, e.loss_scale));
  }
  if (g.submap_nodes.size() > n)
    return reject("graph.submaps",
                  fmt::format("{} submap nodes in a graph of {} nodes", g.submap_nodes.size(), n));
  for (const uint32_t s : g.submap_nodes)
    if (s >= n)
      return reject("graph.submaps", fmt::format("submap node {} in a graph of {} nodes", s, n));
  return std::nullopt;
}

std::optional<Rejection> check_status(const NodeStatus& s) {
  if (s.node_id.empty()) return reject("status.id", "no node id");
  if (auto r = check_stamp(s.header.stamp, "status")) return r;
  if (!std::isfinite(s.uptime_s) || s.uptime_s < 0.0)
    return reject("status.uptime", fmt::format("uptime {} s not finite or negative", s.uptime_s));
  return std::nullopt;
}

}  // namespace sensornet::validation

#include "sensornet/fusion/fusion_core.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

#include "sensornet/geometry/pose2d.hpp"
#include "sensornet/mapping/grid_geometry.hpp"
#include "sensornet/parallel/thread_pool.hpp"
#include "sensornet/registration/global_search.hpp"

namespace sensornet::fusion {
namespace {

std::size_t known_cells(const OccupancyGrid& g) {
  return static_cast<std::size_t>(
      std::count_if(g.data.begin(), g.data.end(), [](int8_t v) { return v >= 0; }));
}

// The world box of the cells known in `now` that were not known (or not in) `old`; both
// axis-aligned (on_robot_map refuses rotated maps).
std::optional<WorldBox> newly_known(const OccupancyGrid& old, const OccupancyGrid& now) {
  std::vector<long> old_x(now.width), old_y(now.height);
  for (uint32_t x = 0; x < now.width; ++x) {
    old_x[x] = static_cast<long>(
        std::floor((now.origin.x + (x + 0.5) * now.resolution - old.origin.x) / old.resolution));
  }
  for (uint32_t y = 0; y < now.height; ++y) {
    old_y[y] = static_cast<long>(
        std::floor((now.origin.y + (y + 0.5) * now.resolution - old.origin.y) / old.resolution));
  }
  long x0 = -1, y0 = -1, x1 = -1, y1 = -1;
  for (uint32_t y = 0; y < now.height; ++y) {
    const bool row_in = old_y[y] >= 0 && old_y[y] < static_cast<long>(old.height);
    for (uint32_t x = 0; x < now.width; ++x) {
      if (now.data[static_cast<std::size_t>(y) * now.width + x] < 0) continue;
      if (row_in && old_x[x] >= 0 && old_x[x] < static_cast<long>(old.width) &&
          old.data[static_cast<std::size_t>(old_y[y]) * old.width +
                   static_cast<std::size_t>(old_x[x])] >= 0)
        continue;
      if (x0 < 0) {
        x0 = x1 = x;
        y0 = y1 = y;
      }
      x0 = std::min<long>(x0, x);
      x1 = std::max<long>(x1, x);
      y0 = std::min<long>(y0, y);
      y1 = std::max<long>(y1, y);
    }
  }
  if (x0 < 0) return std::nullopt;
  const double r = now.resolution;
  auto d = [](long v) { return static_cast<double>(v); };
  return WorldBox{now.origin.x + d(x0) * r, now.origin.y + d(y0) * r, now.origin.x + d(x1 + 1) * r,
                  now.origin.y + d(y1 + 1) * r};
}

// The sensor is at its map's frame origin: how far from it the map observed.
double view_radius(const OccupancyGrid& g) {
  double r2 = 0.0;
  for (uint32_t y = 0; y < g.height; ++y) {
    for (uint32_t x = 0; x < g.width; ++x) {
      if (g.data[static_cast<std::size_t>(y) * g.width + x] < 0) continue;
      const Point2D c = geometry::transform(
          g.origin, Point2D{(x + 0.5) * g.resolution, (y + 0.5) * g.resolution});
      r2 = std::max(r2, c.x * c.x + c.y * c.y);
    }
  }
  return std::sqrt(r2);
}

// Fraction of the map's walls that land in observed robot-map ground when placed at pose.
double coverage(const OccupancyGrid& local, const Pose2D& pose, const OccupancyGrid& robot,
                int threshold) {
  const std::vector<Point2D> walls = registration::occupied_points(local, threshold);
  if (walls.empty()) return 0.0;
  std::size_t in = 0;
  const double inv = 1.0 / robot.resolution;
  for (const Point2D& p : walls) {
    const Point2D w = geometry::transform(pose, p);
    const long x = static_cast<long>(std::floor((w.x - robot.origin.x) * inv));
    const long y = static_cast<long>(std::floor((w.y - robot.origin.y) * inv));
    if (x < 0 || y < 0 || x >= static_cast<long>(robot.width) ||
        y >= static_cast<long>(robot.height))
      continue;
    if (robot.data[static_cast<std::size_t>(y) * robot.width + static_cast<std::size_t>(x)] >= 0)
      ++in;
  }
  return static_cast<double>(in) / static_cast<double>(walls.size());
}

// How much of `before`'s walls `after` (a later map of the same sensor, in the same frame)
// sees as free: a wall counts as freed when `after` observes its cell and has no wall within
// a cell of it (a wall one cell over is the same wall, re-estimated).
struct MapChange {
  std::size_t walls_seen = 0;
  std::size_t walls_freed = 0;
  double fraction() const {
    return walls_seen == 0 ? 0.0
                           : static_cast<double>(walls_freed) / static_cast<double>(walls_seen);
  }
};

MapChange change_between(const OccupancyGrid& before, const OccupancyGrid& after, int threshold) {
  MapChange c;
  const double inv = 1.0 / after.resolution;
  const auto at = [&](long x, long y) -> int {
    if (x < 0 || y < 0 || x >= static_cast<long>(after.width) ||
        y >= static_cast<long>(after.height))
      return OccupancyGrid::kUnknown;
    return after.data[static_cast<std::size_t>(y) * after.width + static_cast<std::size_t>(x)];
  };
  const Pose2D to_after = geometry::inverse(after.origin);
  for (const Point2D& p : registration::occupied_points(before, threshold)) {
    const Point2D q = geometry::transform(to_after, p);  // p: in the sensor's frame
    const long x = static_cast<long>(std::floor(q.x * inv));
    const long y = static_cast<long>(std::floor(q.y * inv));
    if (at(x, y) < 0) continue;
    ++c.walls_seen;
    bool wall_near = false;
    for (long dy = -1; dy <= 1 && !wall_near; ++dy)
      for (long dx = -1; dx <= 1 && !wall_near; ++dx) wall_near = at(x + dx, y + dy) >= threshold;
    if (!wall_near) ++c.walls_freed;
  }
  return c;
}

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("FusionOptions.") + field + ": " + what);
}

}  // namespace

std::string_view to_string(Trigger trigger) {
  switch (trigger) {
    case Trigger::kNone: return "none";
    case Trigger::kFirst: return "first";
    case Trigger::kMotion: return "motion";
    case Trigger::kCoverage: return "coverage";
    case Trigger::kGrowth: return "growth";
    case Trigger::kPeriodic: return "periodic";
    case Trigger::kVerify: return "verify";
    case Trigger::kConfirm: return "confirm";
    case Trigger::kRefine: return "refine";
  }
  return "unknown";
}

void FusionOptions::validate() const {
  registration.validate();
  fit.validate();
  join.validate();
  rebuild_grid.validate();
  rebuild_insert.validate();
  scan_median.validate();
  require(retry_period > 0.0, "retry_period", "must be > 0");
  require(motion_holdoff >= 0.0, "motion_holdoff", "must be >= 0");
  require(min_map_growth > 0.0, "min_map_growth", "must be > 0");
  require(min_guess_coverage > 0.0 && min_guess_coverage <= 1.0, "min_guess_coverage",
          "must be in (0, 1]");
  require(lock_votes >= 1, "lock_votes", "must be >= 1");
  require(refine_period >= 0.0, "refine_period", "must be >= 0");
  require(refine_window_xy > 0.0, "refine_window_xy", "must be > 0");
  require(refine_window_theta > 0.0, "refine_window_theta", "must be > 0");
  require(fit_check_period >= 0.0, "fit_check_period", "must be >= 0");
  require(displaced_fit > 0.0 && displaced_fit < 1.0, "displaced_fit", "must be in (0, 1)");
  require(displaced_checks >= 1, "displaced_checks", "must be >= 1");
  require(rebuild_min_scans >= 1, "rebuild_min_scans", "must be >= 1");
  require(contradicting_maps >= 1, "contradicting_maps", "must be >= 1");
  require(local_map_change > 0.0 && local_map_change < 1.0, "local_map_change",
          "must be in (0, 1)");
}

const OccupancyGrid* SensorRecord::map_for_use() const {
  if (rebuilt) return rebuilt_map ? &*rebuilt_map : nullptr;
  return local_map ? &*local_map : nullptr;
}

FusionCore::FusionCore(const FusionOptions& options) : options_(options) { options_.validate(); }
FusionCore::~FusionCore() = default;

uint64_t FusionCore::registrations() const {
  uint64_t n = 0;
  for (const uint64_t k : by_trigger_) n += k;
  return n;
}
FusionCore::FusionCore(FusionCore&&) noexcept = default;
FusionCore& FusionCore::operator=(FusionCore&&) noexcept = default;

SensorRecord& FusionCore::record(const std::string& id, double t) {
  auto [it, inserted] = sensors_.try_emplace(id);
  if (inserted) {
    it->second.id = id;
    it->second.median = ScanMedian(options_.scan_median);
    it->second.first_seen = t;
    changed_.push_back(id);
  }
  return it->second;
}

void FusionCore::set_guess(const std::string& sensor_id, const Pose2D& guess) {
  record(sensor_id, 0.0).guess = guess;
}

void FusionCore::on_status(const NodeStatus& status, double t) {
  SensorRecord& s = record(status.node_id, t);
  // A restarted sensor starts a fresh local map: a displaced sensor's own map is again
  // the one to use.
  if (s.status && status.uptime_s + 1.0 < s.status->uptime_s && s.rebuilt) {
    s.rebuilt.reset();
    s.rebuilt_map.reset();
    s.rebuilt_scans = 0;
    s.local_map.reset();
  }
  s.status = status;
}

void FusionCore::on_local_map(const OccupancyGrid& map, double t) {
  SensorRecord& s = record(map.map_id, t);
  if (s.state == RegistrationState::kLocked && s.local_map && !s.rebuilt) {
    const MapChange c =
        change_between(*s.local_map, map, options_.registration.search.occupied_threshold);
    if (c.walls_seen >= options_.fit_min_judged && c.fraction() > options_.local_map_change) {
      std::ostringstream why;
      why << "its local map changed wholesale: " << c.walls_freed << " of the " << c.walls_seen
          << " walls of the last one it observes are free in the new one (moved and "
             "restarted, or another source under its id)";
      withdraw_lock(s, why.str());
      s.median.reset();  // its scans are of the new place
    }
  }
  s.view_radius = view_radius(map);
  s.local_map = map;
  ++s.local_map_version;
}

void FusionCore::note_contradiction(const std::string& sensor_id, const std::string& what,
                                    double t) {
  SensorRecord& s = record(sensor_id, t);
  ++s.contradictions;
  if (s.contradiction == what) return;
  s.contradiction = what;
  changed_.push_back(s.id);
}

void FusionCore::withdraw_lock(SensorRecord& s, const std::string& why) {
  s.state = RegistrationState::kSearching;
  ++s.unlocks;
  s.reason = "lock withdrawn: " + why;
  s.candidate.reset();
  s.candidate_votes = 0;
  s.failed_fits = 0;
  s.last_attempt.reset();  // registered again at the next step, as a first try
  changed_.push_back(s.id);
}

std::string FusionCore::contradiction(const OccupancyGrid& map) const {
  if (!robot_map_) return {};
  const bool any_locked = std::any_of(sensors_.begin(), sensors_.end(), [](const auto& kv) {
    return kv.second.state == RegistrationState::kLocked;
  });
  if (!any_locked) return {};  // nothing stands on the current map
  // The walls of the current map the new one observes: a map of the same building from the
  // same robot keeps them (it refines them by a cell, moves a part at a loop closure); one
  // in another frame or of another building frees most of them.
  const MapChange c =
      change_between(*robot_map_, map, options_.registration.search.occupied_threshold);
  if (c.walls_seen < options_.fit_min_judged || c.fraction() <= options_.local_map_change)
    return {};
  std::ostringstream why;
  why << c.walls_freed << " of the " << c.walls_seen
      << " walls of the current robot map it observes are free in it";
  return why.str();
}

void FusionCore::on_motion(const MotionEvent& event, double t) {
  SensorRecord& s = record(event.sensor_id, t);
  ++s.motion_events;
  s.last_motion = t;
  s.motion_since_attempt = true;
}

void FusionCore::on_robot_map(const OccupancyGrid& map, double /*t*/) {
  if (!(map.resolution > 0.0) || map.width == 0 || map.height == 0 ||
      map.data.size() != static_cast<std::size_t>(map.width) * map.height) {
    throw std::invalid_argument("FusionCore::on_robot_map: empty or inconsistent map '" +
                                map.map_id + "'");
  }
  // The global map is joined on the robot map's cells (join_maps): a rotated one would throw
  // there, at every tick after it was taken (found by fuzzing, tests/fuzz/crashes/).
  if (map.origin.theta != 0.0) {
    throw std::invalid_argument("FusionCore::on_robot_map: map '" + map.map_id +
                                "' is not axis-aligned (origin theta " +
                                std::to_string(map.origin.theta) + ", must be 0)");
  }
  const std::string against = contradiction(map);
  if (!against.empty()) {
    robot_map_contradiction_ = against;
    if (++contradicting_in_row_ < options_.contradicting_maps) {
      ++robot_maps_held_back_;
      return;  // held back: the locked sensors say it is not this building's map
    }
    // It persists: the robot's map changed wholesale. Taken, and no lock stands on it.
    for (auto& [id, s] : sensors_) {
      if (s.state == RegistrationState::kLocked) {
        withdraw_lock(s, "the robot map changed wholesale (" +
                             std::to_string(contradicting_in_row_) + " maps in a row: " + against +
                             "); a restarted robot or another building");
      }
    }
  }
  contradicting_in_row_ = 0;
  if (!against.empty()) {
    grown_boxes_.clear();  // a new map altogether: the next tries search everywhere
  } else if (robot_map_) {
    if (const auto b = newly_known(*robot_map_, map))
      grown_boxes_.push_back({robot_version_ + 1, *b});
    while (grown_boxes_.size() > kGrownBoxes) grown_boxes_.pop_front();
  }
  robot_map_ = map;
  ++robot_version_;
  robot_known_cells_ = known_cells(map);
}

void FusionCore::ensure_robot_tools() {
  if (!robot_map_ || tools_version_ == robot_version_) return;
  registrar_ = std::make_unique<Registrar>(*robot_map_, options_.registration);
  scan_fit_ = std::make_unique<ScanFit>(*robot_map_, options_.fit);
  tools_version_ = robot_version_;
}

void FusionCore::on_scan(const LaserScan& scan, double t) {
  SensorRecord& s = record(scan.sensor_id, t);
  s.last_scan = scan;
  ++s.scans;
  s.median.add(scan);
  if (s.state == RegistrationState::kLocked) check_fit(s, scan, t);
  if (s.rebuilt) {
    // The sensor frame is its lidar's frame (mounting identity, as sensor_node's default).
    mapping::insert_scan(*s.rebuilt, scan, Pose2D{}, options_.rebuild_insert);
    ++s.rebuilt_scans;
    ++s.rebuilt_version;
    s.rebuilt_map = s.rebuilt->to_occupancy_grid();
    s.rebuilt_map->map_id = s.id;
  }
}

void FusionCore::check_fit(SensorRecord& s, const LaserScan& scan, double t) {
  if (s.last_fit_check && t - *s.last_fit_check < options_.fit_check_period) return;
  ensure_robot_tools();
  if (!scan_fit_) return;
  s.last_fit_check = t;
  const Fit f = scan_fit_->fit(scan, s.estimate.pose);
  if (f.judged < options_.fit_min_judged) return;
  s.last_fit = f.fraction();
  if (s.last_fit >= options_.displaced_fit) {
    s.failed_fits = 0;
    return;
  }
  if (++s.failed_fits < options_.displaced_checks) return;
  // Moved: set its published map aside and start a fresh one from the next scans.
  s.state = RegistrationState::kDisplaced;
  {
    std::ostringstream why;
    why << "moved: " << options_.displaced_checks << " scan checks in a row: " << s.last_fit
        << " of the returns fit the robot map at the lock (< " << options_.displaced_fit << ")";
    s.reason = s.displaced_because = why.str();
  }
  s.candidate.reset();
  s.candidate_votes = 0;
  ++s.displacements;
  s.failed_fits = 0;
  const OccupancyGrid* basis = s.local_map ? &*s.local_map : nullptr;
  const double res = basis ? basis->resolution : 0.05;
  const int w = basis ? static_cast<int>(basis->width) : 240;
  const int h = basis ? static_cast<int>(basis->height) : 240;
  const Pose2D origin = basis ? basis->origin : Pose2D{-6.0, -6.0, 0.0};
  s.rebuilt.emplace(mapping::GridGeometry(res, origin, w, h), options_.rebuild_grid);
  s.rebuilt_map.reset();
  s.rebuilt_scans = 0;
  s.median.reset();
  s.last_attempt.reset();
  changed_.push_back(s.id);
}

Trigger FusionCore::due(const SensorRecord& s, double t) const {
  const OccupancyGrid* map = s.map_for_use();
  if (map == nullptr || !robot_map_) return Trigger::kNone;
  const uint64_t map_version = s.rebuilt ? s.rebuilt_version : s.local_map_version;
  const bool news =
      robot_version_ != s.attempt_robot_version || map_version != s.attempt_map_version;
  if (!news) return Trigger::kNone;
  if (s.state == RegistrationState::kLocked) {
    if (robot_known_cells_ > s.verify_known_cells &&
        static_cast<double>(robot_known_cells_) >=
            (1.0 + options_.min_map_growth) * static_cast<double>(s.verify_known_cells))
      return Trigger::kVerify;
    if (options_.refine_period > 0.0 && s.last_attempt &&
        t - *s.last_attempt >= options_.refine_period)
      return Trigger::kRefine;
    return Trigger::kNone;
  }
  if (s.rebuilt && s.rebuilt_scans < static_cast<uint64_t>(options_.rebuild_min_scans))
    return Trigger::kNone;
  if (!s.last_attempt) return Trigger::kFirst;
  // A registration passed, and a lock waits for the next ones to agree: each newer robot
  // map is asked at once (a sensor seen only briefly would otherwise wait for a periodic
  // retry, and its run might end first).
  if (s.candidate_votes > 0 && robot_version_ != s.candidate_robot_version)
    return Trigger::kConfirm;
  const double since = t - *s.last_attempt;
  if (s.motion_since_attempt && since >= options_.motion_holdoff) return Trigger::kMotion;
  if (robot_known_cells_ > s.attempt_known_cells &&
      static_cast<double>(robot_known_cells_) >=
          (1.0 + options_.min_map_growth) * static_cast<double>(s.attempt_known_cells))
    return Trigger::kGrowth;
  if (since >= options_.retry_period) return Trigger::kPeriodic;
  if (s.guess && !s.rebuilt &&
      coverage(*map, *s.guess, *robot_map_, options_.registration.search.occupied_threshold) >=
          options_.min_guess_coverage)
    return Trigger::kCoverage;
  return Trigger::kNone;
}

RegistrationResult FusionCore::register_now(const SensorRecord& s, Trigger trigger) const {
  const OccupancyGrid& map = *s.map_for_use();
  std::optional<registration::SearchWindow> window;
  if (trigger == Trigger::kRefine) {
    registration::SearchWindow w;
    w.center = s.estimate.pose;
    w.x_half = w.y_half = options_.refine_window_xy;
    w.theta_half = options_.refine_window_theta;
    window = w;
  } else if (s.guess && !s.rebuilt) {
    window = registrar_->window_around(*s.guess);
  } else if (trigger == Trigger::kGrowth) {
    window = growth_window(s);
  }
  // The sensor's scans as of the robot map (its stamp: the robot's last scan in it), so
  // the pace the two streams came at does not change what is registered. When a sensor's
  // clock runs ahead of the robot's by more than the window, all its scans are taken.
  const double as_of = robot_map_->header.stamp.seconds();
  const double up_to =
      s.median.scans(as_of) >= options_.min_median_scans ? as_of : ScanMedian::kAll;
  std::vector<Point2D> median;
  if (s.median.scans(up_to) >= options_.min_median_scans) median = s.median.points(up_to);
  return registrar_->register_map_in(map, window, median.empty() ? nullptr : &median);
}

std::optional<registration::SearchWindow> FusionCore::growth_window(const SensorRecord& s) const {
  // A growth try only finds candidates: a passed one is confirmed on the next map by a
  // search everywhere (kConfirm), which also judges whether the place is ambiguous.
  if (s.rebuilt || !(s.view_radius > 0.0) || grown_boxes_.empty() ||
      grown_boxes_.front().first > s.attempt_robot_version + 1)
    return std::nullopt;
  std::optional<WorldBox> u;
  for (const auto& [version, b] : grown_boxes_) {
    if (version <= s.attempt_robot_version) continue;
    if (!u) {
      u = b;
      continue;
    }
    u->x0 = std::min(u->x0, b.x0);
    u->y0 = std::min(u->y0, b.y0);
    u->x1 = std::max(u->x1, b.x1);
    u->y1 = std::max(u->y1, b.y1);
  }
  if (!u) return std::nullopt;
  registration::SearchWindow w;
  w.center = {0.5 * (u->x0 + u->x1), 0.5 * (u->y0 + u->y1), 0.0};
  w.x_half = 0.5 * (u->x1 - u->x0) + s.view_radius;
  w.y_half = 0.5 * (u->y1 - u->y0) + s.view_radius;
  w.theta_half = M_PI;
  return w;
}

void FusionCore::attempt_all(const std::vector<std::pair<SensorRecord*, Trigger>>& due, double t) {
  if (due.empty()) return;
  ensure_robot_tools();
  // Each registration reads its own sensor and the shared (const) registrar; the results
  // are applied afterwards in sensor order, so any number of threads gives the same state.
  std::vector<RegistrationResult> results(due.size());
  // An exception leaves its worker thread as it left the one-thread loop: to the caller,
  // before any result is applied.
  std::vector<std::exception_ptr> failed(due.size());
  if (!pool_) pool_ = std::make_unique<parallel::ThreadPool>(options_.threads);
  parallel::parallel_for(*pool_, due.size(), [&](std::size_t i) {
    try {
      results[i] = register_now(*due[i].first, due[i].second);
    } catch (...) {
      failed[i] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
  for (std::size_t i = 0; i < due.size(); ++i) apply(*due[i].first, due[i].second, results[i], t);
}

void FusionCore::apply(SensorRecord& s, Trigger trigger, const RegistrationResult& r, double t) {
  ++by_trigger_[static_cast<std::size_t>(trigger)];
  ++s.attempts;
  attempted_.push_back(s.id);
  s.last_trigger = trigger;
  s.last_result = r;
  s.last_attempt = t;
  s.attempt_robot_version = robot_version_;
  s.attempt_map_version = s.rebuilt ? s.rebuilt_version : s.local_map_version;
  s.attempt_known_cells = robot_known_cells_;
  s.motion_since_attempt = false;
  if (trigger == Trigger::kRefine) {
    // A narrow window only follows the lock as the robot map improves: it cannot see a
    // better place elsewhere, so it neither votes nor withdraws the lock.
    if (!r.accepted) return;
    ++s.accepted;
    const bool moved = s.estimate.pose != r.pose;
    s.estimate.pose = r.pose;
    s.estimate.covariance = r.covariance;
    s.fit_score = r.search_score;
    s.overlap = r.overlap;
    s.failed_fits = 0;
    s.candidate = r.pose;
    if (moved) changed_.push_back(s.id);
    return;
  }
  s.verify_known_cells = robot_known_cells_;
  vote(s, r, t);
}

bool FusionCore::same_solution(const Pose2D& a, const Pose2D& b) const {
  // The global search's own test of distinct solutions: closer than both is the same one.
  const registration::GlobalSearchOptions& o = options_.registration.search;
  return std::hypot(a.x - b.x, a.y - b.y) < o.second_min_distance &&
         std::abs(geometry::wrap_angle(a.theta - b.theta)) < o.second_min_angle;
}

void FusionCore::vote(SensorRecord& s, const RegistrationResult& r, double t) {
  bool withdrawn = false;
  auto unlock = [&](const std::string& why) {
    withdrawn = true;
    s.state = RegistrationState::kSearching;
    ++s.unlocks;
    s.reason = "lock withdrawn: " + why;
    changed_.push_back(s.id);
  };
  if (s.state == RegistrationState::kUnregistered) {
    s.state = RegistrationState::kSearching;
    changed_.push_back(s.id);
  }
  if (!r.accepted) {
    // A second solution nearly as good as the best: the map does not single one place
    // out. A lock whose place is still the best stands (it keeps winning; the grown map
    // has come to hold a look-alike); one whose place is not the best any more falls,
    // and an unlocked sensor's agreement so far counts for nothing.
    if (r.reason == RejectReason::kAmbiguous) {
      const bool lock_still_best = s.state == RegistrationState::kLocked && s.candidate &&
                                   same_solution(*s.candidate, r.search_pose);
      if (!lock_still_best) s.candidate_votes = 0;
      if (s.state == RegistrationState::kLocked && !lock_still_best) {
        unlock("the grown map's best solution is elsewhere, and ambiguous (" + r.detail + ")");
        return;
      }
    }
    if (s.state != RegistrationState::kLocked) {
      const std::string detail = r.detail.empty() ? std::string(to_string(r.reason)) : r.detail;
      if (s.state == RegistrationState::kDisplaced) {
        s.reason = s.displaced_because + "; last try: " + detail;
      } else {
        s.reason = "last try: " + detail;
      }
    }
    return;
  }
  ++s.accepted;
  std::ostringstream where;
  if (s.candidate && same_solution(*s.candidate, r.pose)) {
    if (robot_version_ != s.candidate_robot_version) ++s.candidate_votes;
  } else {
    if (s.state == RegistrationState::kLocked && s.candidate) {
      where << "a registration against the grown map puts it "
            << std::hypot(r.pose.x - s.candidate->x, r.pose.y - s.candidate->y) << " m and "
            << std::abs(geometry::wrap_angle(r.pose.theta - s.candidate->theta)) * 180.0 / M_PI
            << " deg from the lock";
      unlock(where.str());
    }
    s.candidate_votes = 1;
  }
  s.candidate = r.pose;
  s.candidate_robot_version = robot_version_;
  if (s.state != RegistrationState::kLocked && s.candidate_votes < options_.lock_votes) {
    if (!withdrawn) {
      std::ostringstream why;
      why << s.candidate_votes << " of " << options_.lock_votes
          << " registrations against successive robot maps agree";
      s.reason = why.str();
    }
    return;
  }
  const bool moved = !s.has_estimate || s.estimate.pose != r.pose;
  s.has_estimate = true;
  s.estimate.pose = r.pose;
  s.estimate.covariance = r.covariance;
  s.fit_score = r.search_score;
  s.overlap = r.overlap;
  s.failed_fits = 0;
  if (s.state != RegistrationState::kLocked) {
    s.state = RegistrationState::kLocked;
    if (!s.locked_at) s.locked_at = t;
    std::ostringstream why;
    if (s.candidate_votes == 1) {
      why << "1 registration passed (lock.votes 1)";
    } else {
      why << s.candidate_votes << " registrations against successive robot maps agree";
    }
    s.reason = why.str();
    changed_.push_back(s.id);
  } else if (moved) {
    changed_.push_back(s.id);
  }
}

void FusionCore::refine_locked(double t) {
  attempted_.clear();
  if (!robot_map_) return;
  std::vector<std::pair<SensorRecord*, Trigger>> due;
  for (auto& [id, s] : sensors_) {
    if (s.map_for_use() == nullptr || s.attempt_robot_version == robot_version_) continue;
    if (s.state == RegistrationState::kLocked) {
      due.emplace_back(&s, Trigger::kRefine);
    } else if (s.candidate_votes > 0 && s.candidate_robot_version != robot_version_) {
      due.emplace_back(&s, Trigger::kConfirm);  // the final map is one more successive map
    }
  }
  attempt_all(due, t);
}

std::vector<SensorPoseEstimate> FusionCore::step(double t) {
  attempted_.clear();
  std::vector<std::pair<SensorRecord*, Trigger>> due_now;
  for (auto& [id, s] : sensors_) {
    const Trigger trigger = due(s, t);
    if (trigger != Trigger::kNone) due_now.emplace_back(&s, trigger);
  }
  attempt_all(due_now, t);
  std::sort(changed_.begin(), changed_.end());
  changed_.erase(std::unique(changed_.begin(), changed_.end()), changed_.end());
  std::vector<SensorPoseEstimate> out;
  for (const std::string& id : changed_) out.push_back(estimate_of(sensors_.at(id), t));
  changed_.clear();
  return out;
}

SensorPoseEstimate FusionCore::estimate_of(const SensorRecord& s, double t) const {
  SensorPoseEstimate e;
  e.header.stamp = Time::from_seconds(t);
  e.header.frame_id = robot_map_ ? robot_map_->map_id : "map";
  if (e.header.frame_id.empty()) e.header.frame_id = "map";
  e.sensor_id = s.id;
  e.state = s.state;
  if (s.has_estimate) {
    e.pose = s.estimate;
  } else if (s.guess) {
    e.pose.pose = *s.guess;
  }
  e.fit_score = s.fit_score;
  e.overlap = s.overlap;
  e.reason = s.reason;
  if (!s.contradiction.empty()) e.reason += "; contradiction: " + s.contradiction;
  return e;
}

std::optional<OccupancyGrid> FusionCore::global_map(double t) const {
  if (!robot_map_) return std::nullopt;
  std::vector<PlacedMap> placed;
  for (const auto& [id, s] : sensors_) {
    if (s.state != RegistrationState::kLocked || !s.has_estimate) continue;
    const OccupancyGrid* map = s.map_for_use();
    if (map == nullptr) continue;
    placed.push_back({map, s.estimate.pose, 1.0});
  }
  OccupancyGrid g = join_maps(*robot_map_, placed, options_.join);
  g.header.stamp = Time::from_seconds(t);
  g.header.frame_id = robot_map_->header.frame_id.empty() ? "map" : robot_map_->header.frame_id;
  return g;
}

std::vector<FusionCore::Persisted> FusionCore::snapshot() const {
  std::vector<Persisted> out;
  for (const auto& [id, s] : sensors_) {
    Persisted p;
    p.id = id;
    p.state = s.state;
    p.estimate = s.estimate;
    p.has_estimate = s.has_estimate;
    p.fit_score = s.fit_score;
    p.overlap = s.overlap;
    p.locked_at = s.locked_at;
    p.guess = s.guess;
    if (const OccupancyGrid* m = s.map_for_use()) p.map = *m;
    out.push_back(std::move(p));
  }
  return out;
}

void FusionCore::restore(const std::vector<Persisted>& sensors, double t) {
  for (const Persisted& p : sensors) {
    SensorRecord& s = record(p.id, t);
    s.state = p.state;
    s.estimate = p.estimate;
    s.has_estimate = p.has_estimate;
    s.fit_score = p.fit_score;
    s.overlap = p.overlap;
    s.locked_at = p.locked_at;
    if (p.guess) s.guess = p.guess;
    if (p.map) {
      s.local_map = p.map;
      s.view_radius = view_radius(*p.map);
      ++s.local_map_version;
    }
    // A displaced sensor that was never re-placed starts its search over.
    if (s.state == RegistrationState::kDisplaced) s.state = RegistrationState::kSearching;
    if (s.state == RegistrationState::kLocked) {
      // Resumed as it was; the first robot map verifies it like any lock.
      s.last_attempt = t;
      s.candidate = s.estimate.pose;
      s.candidate_votes = options_.lock_votes;
      s.reason = "resumed from the saved state";
    }
    changed_.push_back(p.id);
  }
}

}  // namespace sensornet::fusion

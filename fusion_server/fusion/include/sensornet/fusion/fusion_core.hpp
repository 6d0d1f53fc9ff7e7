#pragma once
// fusion_server's brain without DDS: the registry of sensors, when to register each, the
// lock / displaced state machine, and the global map. The fusion_server binary feeds it
// from DDS, the scenario runner from simulation, and both get the same answers.
//
// States (SensorPoseEstimate.state):
//   unregistered - known (a status, scan or map arrived), never tried;
//   searching    - tried, no registration passed the quality gate yet;
//   locked       - lock_votes registrations against successive robot maps passed the
//                  gate and agree (the same solution by the global search's own test:
//                  closer than second_min_distance and second_min_angle), with no
//                  ambiguous one between them; its pose is
//                  published and its map joined. A lock is checked again by a global
//                  registration each time the robot map has grown by min_map_growth: one
//                  that puts the sensor elsewhere, or finds a second solution as good,
//                  sends it back to searching (the reason says which);
//   displaced    - was locked, but its scans stopped fitting the robot's map at the
//                  locked pose: the sensor was moved. Its published local map now mixes
//                  two places, so it is set aside: a fresh map is built here from the
//                  scans that follow and registered globally (no window) once it has
//                  enough scans. A restart of the sensor (its uptime went back) gives a
//                  fresh local map again, which is then used instead.
//
// Triggers (checked by step(); a registration needs a robot map newer than the last
// attempt's, or a newer local map):
//   first     - the first time a sensor has a local map and there is a robot map;
//   motion    - the sensor saw something move (the robot passing: the robot's map now
//               holds the sensor's surroundings), at most once per motion_holdoff;
//   coverage  - a sensor with a guess whose surroundings the robot map has just come to
//               cover (min_guess_coverage of its walls at the guess land in observed
//               robot-map ground);
//   growth    - the robot map's observed area grew by min_map_growth since the last try;
//   periodic  - retry_period passed since the last try;
//   confirm   - a sensor with a passed registration that is not a lock yet is registered
//               again on each newer robot map (and on the final one at the end of a run);
//   verify    - a locked sensor is registered again over the whole map (its guess window
//               when it has one) when the robot map grew by min_map_growth since its last
//               global registration;
//   refine    - a locked sensor is re-registered in a narrow window around its pose every
//               refine_period, following the robot map as it improves (loop closures);
//               a refinement that fails the gate leaves the lock as it was.
//
// Time is the caller's clock in seconds (simulated or message stamps), so runs replay
// identically.

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sensornet/fusion/map_joiner.hpp"
#include "sensornet/fusion/registration_pipeline.hpp"
#include "sensornet/fusion/scan_fit.hpp"
#include "sensornet/fusion/scan_median.hpp"
#include "sensornet/mapping/inverse_sensor_model.hpp"
#include "sensornet/mapping/log_odds_grid.hpp"
#include "sensornet/messages/laser_scan.hpp"
#include "sensornet/messages/motion_event.hpp"
#include "sensornet/messages/node_status.hpp"
#include "sensornet/messages/occupancy_grid.hpp"
#include "sensornet/messages/sensor_pose_estimate.hpp"

namespace sensornet::parallel {
class ThreadPool;
}

namespace sensornet::fusion {

struct FusionOptions {
  RegistrationOptions registration;
  ScanFitOptions fit;
  JoinOptions join;
  double retry_period = 10.0;       // s
  double motion_holdoff = 2.0;      // s
  double min_map_growth = 0.05;     // fraction of the robot map's observed cells
  double min_guess_coverage = 0.6;  // fraction of a guessed sensor's walls
  // Passed registrations, each against a newer robot map, that must agree before a lock
  // (an ambiguous one resets the count; other rejections do not). A look-alike place wins one
  // registration when the true place is not mapped yet or mapped worse; it keeps winning only while
  // every newer map keeps it so.
  int lock_votes = 2;
  double refine_period = 30.0;        // s; 0 = never refine a locked sensor
  double refine_window_xy = 0.2;      // m
  double refine_window_theta = 0.09;  // rad
  double fit_check_period = 1.0;      // s between scan-fit checks of a locked sensor
  double displaced_fit = 0.5;         // fraction of fitting returns below which a check fails
  int displaced_checks = 8;           // failed checks in a row that make a sensor displaced
  std::size_t fit_min_judged = 50;    // returns in observed ground needed to judge a scan
  int rebuild_min_scans = 20;         // scans in a displaced sensor's fresh map before a try
  // Contradictions between sources. A map that sees as free more than local_map_change of
  // the walls it observes of its predecessor has changed wholesale. A locked sensor's local
  // map that did (moved and restarted; another source under its id) has its lock withdrawn
  // and is registered again. A robot map that did, while sensors are locked on the current
  // one, contradicts them: it is held back; when contradicting_maps in a row do, the robot's
  // map has changed for good (a restarted robot's new frame, another building under its id):
  // it is taken and every lock withdrawn, with that reason. A map from the same robot keeps
  // its predecessor's walls (it refines them by a cell, moves a part at a loop closure).
  int contradicting_maps = 10;
  double local_map_change = 0.5;
  // ICP aligns the per-beam median of the sensor's recent scans once it has this many
  // (the lidar frame is taken as the sensor frame); before that, its map's wall surfaces.
  ScanMedianOptions scan_median;
  std::size_t min_median_scans = 10;
  // Threads the registrations of one step run on (0 = one per hardware thread). Each
  // sensor's registration is its own; any value gives the same results.
  unsigned threads = 0;
  mapping::LogOddsOptions rebuild_grid;
  mapping::ScanInsertOptions rebuild_insert;
  void validate() const;  // std::invalid_argument naming the field
};

enum class Trigger {
  kNone,
  kFirst,
  kMotion,
  kCoverage,
  kGrowth,
  kPeriodic,
  kConfirm,
  kVerify,
  kRefine
};
std::string_view to_string(Trigger trigger);
// An axis-aligned box in the world (m).
struct WorldBox {
  double x0, y0, x1, y1;
};

inline constexpr std::size_t kTriggers = static_cast<std::size_t>(Trigger::kRefine) + 1;

struct SensorRecord {
  std::string id;
  RegistrationState state = RegistrationState::kUnregistered;
  std::optional<Pose2D> guess;  // configured initial guess (world_T_sensor)
  std::optional<OccupancyGrid> local_map;
  uint64_t local_map_version = 0;
  std::optional<NodeStatus> status;
  std::optional<LaserScan> last_scan;
  uint64_t scans = 0;
  uint64_t motion_events = 0;
  ScanMedian median;  // of its recent scans (reset when it is moved)
  bool has_estimate = false;
  Pose2DWithCovariance estimate;
  double fit_score = 0.0;  // the accepted registration's search score
  double overlap = 0.0;
  double first_seen = 0.0;
  std::optional<double> locked_at;  // time of the first lock
  uint64_t attempts = 0;
  uint64_t accepted = 0;
  uint64_t displacements = 0;
  Trigger last_trigger = Trigger::kNone;
  RegistrationResult last_result;
  // Why the sensor is in its state, in words (the last transition, or the last try).
  std::string reason;
  std::string displaced_because;  // the displacement's reason, kept with later tries' ones
  std::string contradiction;      // the last contradiction noted (note_contradiction)
  uint64_t contradictions = 0;
  // The solution the recent full registrations agree on, and how many in a row did.
  std::optional<Pose2D> candidate;
  int candidate_votes = 0;
  uint64_t candidate_robot_version = 0;
  uint64_t unlocks = 0;                // locks withdrawn because a later registration disagreed
  std::size_t verify_known_cells = 0;  // robot map's observed cells at the last full try
  double view_radius = 0.0;            // m: its local map's farthest observed cell from it
  // Trigger bookkeeping.
  std::optional<double> last_attempt;
  uint64_t attempt_robot_version = 0;
  uint64_t attempt_map_version = 0;
  std::size_t attempt_known_cells = 0;
  std::optional<double> last_motion;
  bool motion_since_attempt = false;
  std::optional<double> last_fit_check;
  int failed_fits = 0;
  double last_fit = 0.0;
  // Displaced: the fresh map built here from the scans after the displacement.
  std::optional<mapping::LogOddsGrid> rebuilt;
  uint64_t rebuilt_scans = 0;
  uint64_t rebuilt_version = 0;

  // The map registration and joining use: the fresh one when set aside, else the sensor's.
  const OccupancyGrid* map_for_use() const;
  std::optional<OccupancyGrid> rebuilt_map;  // export of `rebuilt` (kept current)
};

class FusionCore {
 public:
  explicit FusionCore(const FusionOptions& options = {});
  ~FusionCore();
  FusionCore(FusionCore&&) noexcept;
  FusionCore& operator=(FusionCore&&) noexcept;

  void set_guess(const std::string& sensor_id, const Pose2D& guess);
  void on_status(const NodeStatus& status, double t);
  void on_local_map(const OccupancyGrid& map, double t);  // map_id = sensor id
  void on_scan(const LaserScan& scan, double t);          // sensor_id
  void on_motion(const MotionEvent& event, double t);
  void on_robot_map(const OccupancyGrid& map, double t);
  // What the sources say that contradicts itself about a sensor (two publishers under its
  // id): kept with the sensor and told in its estimate's reason; republished when it changes.
  void note_contradiction(const std::string& sensor_id, const std::string& what, double t);

  // Runs the registrations that are due; returns the estimates whose state or pose
  // changed (to publish), stamped t.
  std::vector<SensorPoseEstimate> step(double t);
  // Refines every locked sensor whose last registration predates the current robot map, now
  // (at the end of a run): the estimates saved with the final global map were made on it,
  // not on whichever map the last periodic refinement happened to see. A sensor whose lock
  // waits for agreement is registered on it too (a vote like any other). The next step()
  // returns the estimates that changed.
  void refine_locked(double t);

  // The robot map joined with every locked sensor's map; nullopt before a robot map.
  std::optional<OccupancyGrid> global_map(double t) const;
  SensorPoseEstimate estimate_of(const SensorRecord& record, double t) const;

  const std::map<std::string, SensorRecord>& sensors() const { return sensors_; }
  const OccupancyGrid* robot_map() const { return robot_map_ ? &*robot_map_ : nullptr; }
  uint64_t robot_map_version() const { return robot_version_; }
  const FusionOptions& options() const { return options_; }
  // Where a growth try (Trigger::kGrowth) of `s` searches: within its view radius of the
  // robot map cells that became known since its last try (nullopt: everywhere). A place in
  // ground mapped before, that the sensor's own grown map now matches, is left to the
  // periodic, motion and coverage tries, which search everywhere.
  std::optional<registration::SearchWindow> growth_window(const SensorRecord& s) const;
  uint64_t registrations() const;
  // Of them, by what triggered them (indexed by Trigger; kNone's is 0): where the
  // registration work goes, per sensor and per robot map.
  const std::array<uint64_t, kTriggers>& registrations_by_trigger() const { return by_trigger_; }
  // The sensors registered by the last step() or refine_locked(), in order (their records
  // hold the trigger and the result): what a debug log reports of every try.
  const std::vector<std::string>& attempted() const { return attempted_; }
  // Robot maps held back because they contradicted the locked sensors, and why the last one.
  uint64_t robot_maps_held_back() const { return robot_maps_held_back_; }
  const std::string& robot_map_contradiction() const { return robot_map_contradiction_; }

  // Persistence: what a restart needs (estimates, states, the maps used).
  struct Persisted {
    std::string id;
    RegistrationState state = RegistrationState::kUnregistered;
    Pose2DWithCovariance estimate;
    bool has_estimate = false;
    double fit_score = 0.0;
    double overlap = 0.0;
    std::optional<double> locked_at;
    std::optional<Pose2D> guess;
    std::optional<OccupancyGrid> map;
    // The pose the map joining gave a locked sensor (fusion_server's driver, not the core,
    // fills and reads it), kept beside its state so that a restart publishes the sensor
    // where it was published before, until the next joint solve.
    std::optional<Pose2D> joint_pose;
    std::size_t joint_edges = 0;
  };
  std::vector<Persisted> snapshot() const;
  // Restores sensors (their maps stand in until the sensor sends a new one).
  void restore(const std::vector<Persisted>& sensors, double t);

 private:
  SensorRecord& record(const std::string& id, double t);
  Trigger due(const SensorRecord& s, double t) const;
  // One registration of `s` on the current robot map (reads only; safe to run for
  // several sensors at once), then what its result does to the sensor's state.
  RegistrationResult register_now(const SensorRecord& s, Trigger trigger) const;

  void apply(SensorRecord& s, Trigger trigger, const RegistrationResult& r, double t);
  // Registers every (sensor, trigger) over the pool and applies the results in order.
  void attempt_all(const std::vector<std::pair<SensorRecord*, Trigger>>& due, double t);
  void vote(SensorRecord& s, const RegistrationResult& r, double t);
  bool same_solution(const Pose2D& a, const Pose2D& b) const;
  void check_fit(SensorRecord& s, const LaserScan& scan, double t);
  void ensure_robot_tools();
  // Why `map` contradicts the locked sensors (see FusionOptions::contradicting_maps); empty
  // when it does not.
  std::string contradiction(const OccupancyGrid& map) const;
  void withdraw_lock(SensorRecord& s, const std::string& why);

  FusionOptions options_;
  std::map<std::string, SensorRecord> sensors_;
  std::optional<OccupancyGrid> robot_map_;
  uint64_t robot_version_ = 0;
  // Per robot map version: the world box of the cells that became known with it (the last
  // kGrownBoxes versions; older tries search everywhere).
  static constexpr std::size_t kGrownBoxes = 256;
  std::deque<std::pair<uint64_t, WorldBox>> grown_boxes_;
  std::size_t robot_known_cells_ = 0;
  std::unique_ptr<Registrar> registrar_;
  std::unique_ptr<ScanFit> scan_fit_;
  std::unique_ptr<parallel::ThreadPool> pool_;  // for attempt_all; started on first use
  uint64_t tools_version_ = 0;
  std::array<uint64_t, kTriggers> by_trigger_{};
  std::vector<std::string> changed_;  // ids whose estimate or state changed since step()
  std::vector<std::string> attempted_;
  int contradicting_in_row_ = 0;
  uint64_t robot_maps_held_back_ = 0;
  std::string robot_map_contradiction_;
};

}  // namespace sensornet::fusion

# fusion_server configuration. Every key is shown with its default; unknown keys and
# out-of-range values are errors that name the key.

log_level: info              # trace, debug, info, warn, error, critical, off

fusion:
  registration:              # one registration: global search, ICP, quality gate
    guess_window_xy: 1.0     # m: with a guess, the search covers guess +- this
    guess_window_theta: 0.35 # rad (20 deg)
    target_margin: 1.0       # m of robot-map walls around the match given to ICP
    search:                  # branch-and-bound correlative matching (Olson 2009; Hess et al. 2016)
      coarse_factor: 4       # the first stage's lattice is this many robot-map cells
      min_score: 0.3         # below this mean likelihood nothing is a solution
      pyramid_depth: 5       # levels of the coarse stage's precomputation grids
      candidates: 3          # distinct coarse solutions refined at full resolution
      second_min_distance: 1.0   # m: a second solution this far from the best is distinct ...
      second_min_angle: 0.3490658503988659   # rad (20 deg): ... or this far in heading
      occupied_threshold: 65 # map cells >= this are walls
    icp:                     # point-to-line ICP (Censi 2008)
      backend: ours          # ours | pcl_icp | pcl_gicp (PCL baselines, builds with PCL only)
      max_iterations: 100
      max_correspondence_distance: 0.5   # m, first iteration
      min_correspondence_distance: 0.1   # m, floor of the shrinking schedule
      kernel_scale: 0.05     # m: Huber kernel
      trim_fraction: 0.9     # fraction of correspondences kept above the floor
    gate:                    # accept only when every check passes
      min_points: 60         # walls (occupied cells) in the local map
      min_search_score: 0.6  # mean likelihood of the global match (0..1)
      max_ambiguity: 0.85    # a distinct second solution scoring this fraction of the best: ambiguous
      max_refinement_shift: 0.25   # m: ICP moved further from the global match: they disagree
      max_refinement_turn: 0.09    # rad
      min_overlap: 0.75      # fraction of local walls within overlap_distance of robot walls
      overlap_distance: 0.1  # m
      max_unmapped: 0.1      # fraction of local walls in robot-map ground never observed: not mapped yet
      max_contradiction: 0.1 # fraction of local walls in robot free ground, or of robot walls the sensor saw through
      max_rms: 0.06          # m: point-to-line RMS of the aligned walls
      min_degeneracy: 0.005  # smallest / largest eigenvalue of ICP's information (corridors ~0)
      max_slide: 0.25        # m: along ICP's weakest direction the score stays within max_ambiguity this far
      max_position_sigma: 0.02   # m
      max_heading_sigma: 0.01    # rad
  lock:                      # when registrations become a lock (and stop being one)
    votes: 2                 # registrations in a row, against successive robot maps, that agree
  triggers:                  # when an unlocked sensor is tried again
    retry_period: 10.0       # s: at least this often
    motion_holdoff: 2.0      # s: motion in view (the robot passing) triggers at most this often
    min_map_growth: 0.05     # the robot map's observed area grew by this fraction
    min_guess_coverage: 0.6  # a guessed sensor's walls at the guess fall in mapped ground
    refine_period: 30.0      # s: locked sensors are refined in a narrow window; 0 = never
    refine_window_xy: 0.2    # m
    refine_window_theta: 0.09  # rad
  displacement:              # a locked sensor whose scans stop fitting has been moved
    fit_check_period: 1.0    # s between checks
    displaced_fit: 0.5       # fraction of returns near robot walls below which a check fails
    displaced_checks: 8      # failed checks in a row
    fit_min_judged: 50       # returns in mapped ground needed to judge a scan
    rebuild_min_scans: 20    # scans in the fresh map before it is registered again
    wall_distance: 0.15      # m: a return this close to a robot wall fits
    range_cutoff: 5.0        # m
  contradiction:             # a map that frees most of its predecessor's walls changed wholesale
    map_change: 0.5          # fraction of the last map's walls (that it observes) now free
    robot_maps: 10           # such robot maps in a row (held back till then) before one is taken,
                             # every lock withdrawn; a locked sensor's such local map withdraws its lock
  join:                      # the global map: log-odds sum of the robot map and placed sensor maps
    robot_weight: 1.0
    clamp_min_probability: 0.12
    clamp_max_probability: 0.97
  joining:                   # map joining with robot_node's back end (sensornet/robot/graph and
                             # robot/submap): the locked sensors solved into the robot's pose graph,
                             # the global map made of its submaps at the solved poses
    enabled: false           # off: the robot map joined with the sensors at their registrations
    min_period: 10.0         # s between solves (and only for a new graph or another set of locks)
    submap_weight: 0.5       # each scan is in two submaps: 0.5 counts it once
    min_known: 0.5           # a submap is matched when it observed this share of a sensor's walls
    min_inliers: 60          # a match needs this many sensor walls on submap walls
    min_edges: 2             # a sensor matched fewer times keeps its registration
    max_rms: 0.06            # m: point-to-line RMS of a kept match

server:
  robot_id: robot            # whose map (OccupancyGrid.map_id on sensornet/robot/map) to use
  state_dir: ""              # persist estimates and maps here, resume after a restart; "" = off
  output_dir: ""             # write global.pgm/.yaml/.png here; "" = off
  step_rate_hz: 2.0          # registrations are considered this often, and on each new robot map
  registration_threads: 0    # the registrations of a step run on this many; 0 = one per core
  global_map_rate_hz: 1.0    # the global map at most this often (<= 1)
  status_rate_hz: 1.0
  save_period_s: 10.0        # state and map files at most this often, and at exit
  publisher_timeout_s: 5.0   # a second publisher under a sensor's (or the robot's) id is ignored,
                             # and flagged, until the first has been silent this long (a restart)
  guesses: []                # initial guesses: [{id: s0, pose: [x, y, theta]}, ...]

# What peers, recordings and logs may send (common/validation/include/sensornet/validation/
# input_bounds.hpp): an input outside these is rejected whole, counted per reason in the
# status (rejected.<reason>) and logged once per source. Bounds of sensors and robots, not
# of a building.
input:
  min_resolution: 0.001      # m per cell: no lidar resolves below a millimetre
  max_resolution: 1.0        # m per cell: a coarser map shows nothing of a building
  world_extent: 10000        # m: maps and poses lie within +-this of their frame's origin
  max_map_cells: 100000000   # cells in one map (100 MB): a 500 m square at 5 cm
  max_beams: 10000           # per scan: the densest 2D lidars give ~3 000 a turn
  max_range: 1000            # m: a finite reading beyond it is no 2D lidar's
  max_scan_duration: 1.0     # s from first to last beam: every 2D lidar turns at >= 1 Hz
  max_speed: 10              # m/s between two odometry samples: no indoor robot is faster
  max_turn_rate: 12.57       # rad/s (two turns a second)
  odometry_stamp_jitter: 0.2 # s: odometry is stamped on arrival; a driver that buffers
                             # stamps samples a period apart at once (Intel: 0.1 ms apart)
  odometry_reset_after: 2.0  # s a jump must persist, self-consistent, to be taken as a reset
  max_graph_nodes: 1000000   # nodes of a robot's pose graph (robot/graph), 10 x as many edges:
                             # a node every 0.2 m of path is 200 km

dds:
  vendor: ""                 # fastdds or cyclonedds; "" = $SENSORNET_DDS, else fastdds
  domain: 0                  # 0..232
  loopback: true             # 127.0.0.1 only, unicast discovery (all nodes on one machine)
  peers: []                  # unicast discovery peers (IPv4 addresses)
  multicast: true            # false: only the peers listed are discovered (no SPDP multicast)
  max_message_bytes: 0       # largest UDP datagram; 0 = the interfaces' MTU less IP + UDP headers
                             # (1472 on Ethernet): larger samples go as RTPS fragments
  participants_per_host: 32  # unicast discovery tries this many participants per peer address
  discovery_server: ""       # "IP:PORT" of a Fast DDS Discovery Server (docs/benchmarks.md, scale); "" = simple
  shared_memory: true        # Fast DDS shared memory between participants of one host
  # security:                # DDS Security (docs/security.md); absent: off. This node's folder
  #   folder: /etc/sensornet/pki   # from sensornet-pki (OUT/nodes/NAME), or the six files one by
  #                            # one: identity_ca, certificate, private_key, permissions_ca,
  #                            # governance, permissions (and crl, optional)

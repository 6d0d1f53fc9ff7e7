# robot_node configuration. Every key is shown with its default; unknown keys and
# out-of-range values are errors that name the key. Offline runs
# (robot_node --carmen LOG --out DIR) read only log_level, slam and backend.

log_level: info              # trace, debug, info, warn, error, critical, off

slam:                        # grid FastSLAM (robot_node/slam/fastslam.hpp)
  particles: 30
  seed: 1                    # the same seed gives the same result, on any number of threads
  threads: 0                 # worker threads for the particle updates; 0 = one per core
  linear_update: 0.5         # m of odometry travel that triggers a filter step
  angular_update: 0.25       # rad of odometry rotation that triggers a filter step
  resample_threshold: 0.5    # resample when the effective sample size < this x particles
  min_match_score: 0.15      # mean likelihood-field value below which a match failed (odometry used)
  proposal_linear: 0.02      # m: lattice spacing of the improved proposal around a match
  proposal_angular: 0.01     # rad
  match_from_sample: false   # start matches from a motion-model sample instead of the prediction
  track_scans: false         # true: match every scan between steps against the best map (its path and the next step's
                             # motion); the benchmark's raw logs want it (docs/benchmarks.md); false: odometry between steps
  use_sensor_maps: false     # live: sensors' local maps, placed at fusion_server's locked poses, also weigh particles
  sensor_evidence_weight: 1.0  # weight of that evidence against the robot's own map
  map:
    resolution: 0.05         # m per cell
    p_hit: 0.7               # P(occupied | beam ended in the cell)
    p_miss: 0.4              # P(occupied | beam passed through the cell)
    p_min: 0.12              # clamps of the cell probability
    p_max: 0.97
    p_occupied: 0.6          # cells above this are obstacles in the likelihood field
    field_sigma: 0.05        # m: spread of an obstacle in the likelihood field
    field_radius: 3          # cells: reach of an obstacle in the field
  matcher:
    angular_search: 0.0      # rad: heading window scanned before the climb (0 = none)
    angular_search_step: 0.01
    linear_step: 0.1         # m: first step of the hill climb (halved when stuck)
    angular_step: 0.05       # rad
    refinements: 6           # halvings before the climb stops
    max_evaluations: 400     # bound on score evaluations per match
    z_random: 0.05           # likelihood floor per beam
    temperature: 15.0        # log-likelihoods are divided by this (beams are not independent)
    heading_prior_dof: 3.0   # scan tracking's heading prior is Student-t with these degrees of freedom
                             # (0 = Gaussian): slipping wheels misreport turns far beyond a Gaussian tail
  motion:                    # odometry motion model (Probabilistic Robotics 5.4)
    alpha1: 0.05             # rotation variance per rotation^2
    alpha2: 0.01             # rotation variance per translation^2
    alpha3: 0.05             # translation variance per translation^2
    alpha4: 0.01             # translation variance per rotation^2
  scan:
    range_cutoff: 15.0       # m: longer returns clear free space only
    range_min: 0.05          # m: closer returns are ignored
    match_decimation: 2      # every n-th return is used for matching
    correct_motion: true     # motion-distortion correction when scans carry beam times
    mounting: [0.0, 0.0, 0.0]  # lidar pose in the robot frame

backend:                     # submap pose graph with loop closure behind FastSLAM (robot_node/backend)
  enabled: true              # true: the back end's optimised path and map are the answer (robot_node --backend on);
                             # false: FastSLAM's best particle (better on no log measured: docs/benchmarks.md)
  input: odometry            # the chain of scans from: odometry (wheel odometry, each scan refined
                             # against its submaps) or front_end (the best particle's motions)
  run_front_end: false       # input odometry: run the particle filter alongside anyway (its path in
                             # frontend_trajectory.txt, for comparison); it adds nothing to the answer
  resolution: 0.05           # m: submaps and the final map
  max_range: 15.0            # m: longer returns only clear free space
  submap_travel: 3.0         # m of path (rotation counts rotation_travel_radius m per rad) per new submap;
                             # every scan goes into the two newest submaps
  rotation_travel_radius: 1.0
  node_travel: 0.2           # m of path between scans given a pose-graph node (0: every scan); the
                             # scans between hang on the last node at their matched pose
  local_matching: true       # point-to-line ICP of each scan against its submap before insertion
  local_max_correction: 0.3  # m: larger ICP corrections are refused (the motion is kept)
  local_max_rotation: 0.2    # rad
  local_min_inlier_fraction: 0.1   # of the scan's points with a correspondence
  local_max_rms: 0.05        # m: RMS point-to-line distance of an accepted match
  local_motion_prior: true   # where a scan constrains its match less than the input motion's sigma (the
                             # motion_* model below) does, the motion decides (docs/benchmarks.md)
  local_heading_slip: 3.0    # a turning scan is also matched from headings within +- this x the logged
                             # rotation (odometry that leaves out part of a spin); 0: from the prediction only
  local_search: true         # where the motion's 3 sigma (motion_* below) reaches past ICP's 0.1 m basin,
                             # a correlative search over that window gives ICP a second start (scans far
                             # apart with rough odometry); a robot logging every scan hardly reaches it
  points_per_independent: 16.0  # returns per independent one in a match's information
  min_translation_sigma: 0.005  # m: floor of a consecutive constraint's sigma
  min_rotation_sigma: 0.002  # rad
  motion_edges: false        # true: odometry edges between graph nodes and local-match edges shaped by
                             # their ICP (weak along a corridor's axis); docs/benchmarks.md
  motion_min_sigma: 0.01     # the input motion between graph nodes is an edge too, sigma (m, rad) =
  motion_sigma_per_metre: 0.1   # this + per_metre x distance + per_radian x rotation: it holds the
  motion_sigma_per_radian: 0.1  # chain where scan matches leave a direction free (a corridor's axis)
  closure_search_travel: 0.5 # m of path between scans searched for loop closures
  window_xy_base: 1.0        # m: half-width of the closure search window around the estimate ...
  window_xy_per_metre: 0.05  # ... growing per metre of path since the last accepted closure ...
  window_xy_max: 6.0         # ... up to this (then: lost, every heading searched)
  window_theta_base: 0.35    # rad, likewise
  window_theta_per_metre: 0.02
  window_theta_max: 1.0
  closure_reach: 6.0         # m: submaps farther than this plus the window are not searched
  closure_exclude_recent_submaps: 2  # the scan's newest submaps are tied already, not searched
  closure_max_submaps_per_scan: 3    # nearest finished submaps searched per scan
  closure_min_score: 0.6     # mean likelihood (0..1) of an accepted closure
  closure_max_second_ratio: 0.9  # ambiguous (refused) when a distinct second solution scores above this x best
  closure_loss_scale: 5.0    # Cauchy scale of closure edges (whitened sigmas)
  closure_sigma_factor: 3.0  # closure edges count this many times less precise than a consecutive match
  gnc_scale_factors: [100.0, 20.0, 5.0, 1.0]  # graduated non-convexity: loss scale factors of each solve
  outlier_strikes: 0         # background solves in a row flagging a closure before it is dropped (0: only at the end)
  optimize_every_closures: 4 # accepted closures between background optimisations
  optimize_every_travel: 0.0 # m of path (submap_travel's measure) at least between their starts
  optimize_latency_scans: 20 # scans between an optimisation's start and when its result is applied
  background: true           # false: solve inline (the same results)
  optimizer_iterations: 30
  final_optimizer_iterations: 100
  final_outlier_rounds: 3    # at the end: rounds of solving and dropping flagged closures
  search_min_score: 0.45     # branch-and-bound pruning floor
  search_partitions: 1       # heading partitions of each closure search (the result depends on them)
  search_threads: 1          # threads running them (the result does not depend on it)
  search_cache_mb: 64.0      # MB of finished submaps' search pyramids kept; the least recently searched
                             # are rebuilt from their scans when needed again (the result does not depend on it)

live:                        # DDS mode (robot_node --config FILE)
  robot_id: robot            # Odometry.robot_id to follow; key of the pose, path and map
  map_rate_hz: 1.0           # map at most this often (<= 1), per second of the scans' stamps: a replay
                             # at any pace (or a backlog) gives the maps a live run would
  pose_rate_hz: 10.0         # per second of the node's clock
  trajectory_rate_hz: 1.0    # per second of the scans' stamps, like the map
  status_rate_hz: 1.0

publish:                     # live, with the back end on: what fusion_server joins maps on
  graph_period: 2.0          # s of the scans' stamps at least between two sensornet/robot/graph
                             # samples (the graph after an applied optimisation or a newly finished
                             # submap; each finished submap goes on sensornet/robot/submap once)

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

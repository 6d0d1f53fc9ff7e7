# robot_node configuration. Every key is shown with its default; unknown keys and
# out-of-range values are errors that name the key. Offline runs
# (robot_node --carmen LOG --out DIR) read only log_level and slam.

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
  track_scans: true          # match every scan between steps against the best map (its path and the next step's motion); false: odometry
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

live:                        # DDS mode (robot_node --config FILE)
  robot_id: robot            # Odometry.robot_id to follow; key of the pose, path and map
  map_rate_hz: 1.0           # map at most this often (<= 1)
  pose_rate_hz: 10.0
  trajectory_rate_hz: 1.0
  status_rate_hz: 1.0

dds:
  vendor: ""                 # fastdds or cyclonedds; "" = $SENSORNET_DDS, else fastdds
  domain: 0                  # 0..232
  loopback: true             # 127.0.0.1 only, unicast discovery (all nodes on one machine)
  peers: []

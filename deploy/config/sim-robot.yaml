# sensornet-sim-robot configuration: a simulated robot with a UTM-30LX driving the Intel
# lab along the corrected log's reference trajectory, publishing odometry on
# sensornet/robot/odom and scans on sensornet/robot/scan.
# Every key is shown with its default (except world.carmen and path, which have none);
# unknown keys and out-of-range values are errors that name the key. Paths are
# relative to the directory this file is in.

robot_id: robot              # the robot's id: Odometry.robot_id, NodeStatus.node_id
log_level: info              # trace, debug, info, warn, error, critical, off

world:                       # ground truth the lidar sees
  carmen: ../../data/carmen/intel-corrected.log.gz   # required: a corrected CARMEN log mapped at its poses
  resolution: 0.05           # m per cell of the world map (0.01..1)
  # yaml: map.yaml           # a map_server map: not supported yet (an error naming world.yaml)

path:                        # exactly one of trajectory or waypoints
  trajectory: carmen         # "carmen" = the world's log; or the path of a corrected CARMEN log.
                             # The robot follows its FLASER poses exactly at their timestamps,
                             # interpolating linearly in between (the log's laser poses are
                             # taken as robot poses: Intel's laser offset is 0)
  # waypoints: [[0.6, 0.0], [3.0, 0.0]]   # [x, y] in m: turn on the spot, drive straight
  speed: 0.5                 # m/s along waypoint legs (> 0)
  max_angular_rate: 1.0      # rad/s turning on the spot at waypoints (> 0)
  # initial_heading: 0.0     # rad at waypoints[0]; default: facing the next waypoint
  scan_timing: periodic      # periodic (every lidar.scan_every device periods) | trajectory
                             # (one scan at each of path.trajectory's timestamps)
  unordered: skip            # a log whose timestamps do not always increase (Intel has 4 such
                             # lines, Orebro's are all 0): skip (drop those poses) | error |
                             # index (ignore the timestamps: pose k at k * index_period)
  index_period: 1.0          # s between poses for unordered: index (> 0)

lidar:
  model: utm30lx             # utm30lx (1081 beams, 270 deg, 30 m, 25 ms) | urg04lx (683 beams, 240 deg, 5.6 m, 100 ms)
  sensor_id: ""              # LaserScan.sensor_id; "" = robot_id
  mounting: [0.0, 0.0, 0.0]  # lidar pose in the robot frame: x, y (m), theta (rad)
  scan_every: 1              # one scan every this many device periods (0 = no scans)
  distortion: false          # true: beams cast at their own time while the robot moves (spinning
                             # mirror), so scans carry motion distortion; false: instantaneous scans
  noise: true                # range noise of the device model (false: exact, rounded to 1 mm)

odometry:
  rate_hz: 50.0              # odometry messages per second; 0 = one per scan, at the scan's stamp
  noise:                     # Probabilistic Robotics table 5.6, applied to each odometry increment
                             # (variances: rot1 ~ alpha1 rot1^2 + alpha2 trans^2, trans ~ alpha3
                             # trans^2 + alpha4 (rot1^2 + rot2^2), rot2 like rot1). The drift
                             # scales with the increment, i.e. with 1/rate_hz: a straight run of
                             # L m in steps of d m ends with heading variance 2 alpha2 L d
    alpha1: 0.02             # rad^2 per rad^2 of rotation
    alpha2: 0.01             # rad^2 per m^2 of translation
    alpha3: 0.02             # m^2 per m^2 of translation
    alpha4: 0.001            # m^2 per rad^2 of rotation
    scale_error: 0.0         # systematic: measured translation = (1 + this) x true (> -1)
    heading_drift: 0.0       # systematic: rad of extra rotation per m travelled

seed: 1                      # noise seed (lidar and odometry): the same seed gives the same output
realtime: true               # pace the messages to the wall clock; false = as fast as possible
realtime_factor: 1.0         # simulated seconds per wall second when realtime (> 0)
stamps: wall                 # wall: the path starts now (trajectory stamps shifted) | path: as given
                             # (waypoints start at 0, trajectories keep the log's timestamps)
wait_for_reader: 10.0        # s to wait for readers of sensornet/robot/scan and /odom, then for the
                             # first odometry sample's acknowledgement, before driving (then it
                             # starts anyway, with a warning); 0 = do not wait
wait_for_readers: 1          # how many readers of each (robot_node; + 1 for a recorder)
status_rate_hz: 1.0          # NodeStatus (role robot-sim) on sensornet/status
progress_interval: 5.0       # s between progress lines in the log (0 = none)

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

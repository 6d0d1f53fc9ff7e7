# sensor_node configuration: a simulated URG-04LX-UG01 standing in the Intel lab.
# Every key is shown with its default; unknown keys and out-of-range values are
# errors that name the key. Paths are relative to the directory this file is in.

node_id: s0                  # required: the sensor id used as DDS key on every topic
log_level: info              # trace, debug, info, warn, error, critical, off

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

source:
  type: sim                  # sim | hokuyo | carmen
  sim:
    world:                   # ground truth: a corrected CARMEN log mapped at its poses ...
      carmen: ../../data/carmen/intel-corrected.log.gz
      resolution: 0.05       # m per cell of the world map
      # yaml: world.yaml     # ... or a map_server map (PGM/PNG + YAML) instead of carmen
    model: urg04lx           # urg04lx | utm30lx
    pose: [0.6, 0.0, 0.0]    # true pose of the sensor in the world: x, y (m), theta (rad)
    seed: 1                  # noise seed: the same seed gives the same scans
    realtime: true           # pace scans to the wall clock at the device's period
    max_scans: 0             # stop after this many scans (0 = never)
    scan_interval: 0         # revolutions skipped between scans, 0..9 (SCIP 2.0 MD's scan interval): 9 = 1 Hz on a URG-04LX
    walkers: []              # people walking in view: [{radius: 0.2, speed: 1.0, path: [[x, y], ...]}]
  hokuyo:
    device: /dev/ttyACM0     # serial device of the URG (a udev rule can give it a stable name)
    baud: 115200
    mode: continuous         # continuous (MD) | single (GD)
  carmen:
    file: ""                 # a CARMEN log (.log or .log.gz): its scans replayed as this sensor's
    rate: 1.0                # replay speed against the log's timestamps (0 = as fast as possible)

mounting: [0.0, 0.0, 0.0]    # lidar pose in the sensor unit's frame: x, y (m), theta (rad)
# initial_guess: [x, y, theta]   # optional rough pose in the world, narrows the fusion search

map:
  resolution: 0.05           # m per cell of the local map
  size: 12.0                 # m: the local map is a square of this side centred on the sensor
  range_cutoff: 5.0          # m: returns beyond are ignored (as in the original units)
  no_return_clear: 5.0       # m: a beam with no return clears free space this far (capped by range_cutoff)

publish:
  map_rate_hz: 1.0           # local map at most this often ...
  map_change_fraction: 0.005 # ... and only when this fraction of cells changed class (0 = always)
  status_rate_hz: 1.0

motion:
  enabled: true
  warmup_scans: 20           # scans mapped before motion is reported (the map must know free space)
  free_probability: 0.2      # a point in a cell below this occupancy probability is "moving"
  min_points: 3              # points needed in one event

# What the lidar's scans may be (common/validation/include/sensornet/validation/
# input_bounds.hpp; the map and odometry keys there do not apply to a sensor). The device's
# NaN and negative readings are sent as -inf (no reading); a scan outside these bounds is
# neither mapped nor sent, and is counted in the status (rejected.<reason>).
input:
  max_beams: 10000           # per scan: the densest 2D lidars give ~3 000 a turn
  max_range: 1000            # m: a finite reading beyond it is no 2D lidar's
  max_scan_duration: 1.0     # s from first to last beam: every 2D lidar turns at >= 1 Hz

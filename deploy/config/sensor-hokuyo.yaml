# sensor_node on a real unit: a Hokuyo URG-04LX-UG01 on USB (SCIP 2.0).
# Keys not shown take the defaults documented in sensor-sim.yaml.
node_id: s0
log_level: info
dds:
  vendor: ""                 # "" = $SENSORNET_DDS, else fastdds
  domain: 0
  loopback: false            # a real LAN: multicast discovery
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
  type: hokuyo
  hokuyo:
    device: /dev/ttyACM0     # or the udev name, e.g. /dev/hokuyo
    baud: 115200             # ignored by USB URGs, used by RS-232 ones
    mode: continuous         # continuous (MD) | single (GD)
mounting: [0.0, 0.0, 0.0]
map:
  resolution: 0.05
  size: 12.0
  range_cutoff: 5.0
  no_return_clear: 4.0       # the URG-04LX guarantees detection to 4 m only
publish:
  map_rate_hz: 1.0
  map_change_fraction: 0.005
  status_rate_hz: 1.0
motion:
  enabled: true
  warmup_scans: 20
  free_probability: 0.2
  min_points: 3

# What the lidar's scans may be (common/validation/include/sensornet/validation/
# input_bounds.hpp; the map and odometry keys there do not apply to a sensor). The device's
# NaN and negative readings are sent as -inf (no reading); a scan outside these bounds is
# neither mapped nor sent, and is counted in the status (rejected.<reason>).
input:
  max_beams: 10000           # per scan: the densest 2D lidars give ~3 000 a turn
  max_range: 1000            # m: a finite reading beyond it is no 2D lidar's
  max_scan_duration: 1.0     # s from first to last beam: every 2D lidar turns at >= 1 Hz

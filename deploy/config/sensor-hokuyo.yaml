# sensor_node on a real unit: a Hokuyo URG-04LX-UG01 on USB (SCIP 2.0).
# Keys not shown take the defaults documented in sensor-sim.yaml.
node_id: s0
log_level: info
dds:
  vendor: ""                 # "" = $SENSORNET_DDS, else fastdds
  domain: 0
  loopback: false            # a real LAN: multicast discovery
  peers: []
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

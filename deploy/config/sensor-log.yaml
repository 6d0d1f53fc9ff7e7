# sensor_node replaying a recorded CARMEN log as if it were its lidar (the scans are
# inserted in the sensor's own frame; the log's poses are not used).
# Keys not shown take the defaults documented in sensor-sim.yaml.
node_id: log0
dds:
  loopback: true
source:
  type: carmen
  carmen:
    file: ../../data/icp/laserazosSM3.log.gz
    rate: 1.0                # 1 = as recorded, 0 = as fast as possible
map:
  range_cutoff: 5.0

# What the lidar's scans may be (common/validation/include/sensornet/validation/
# input_bounds.hpp; the map and odometry keys there do not apply to a sensor). The device's
# NaN and negative readings are sent as -inf (no reading); a scan outside these bounds is
# neither mapped nor sent, and is counted in the status (rejected.<reason>).
input:
  max_beams: 10000           # per scan: the densest 2D lidars give ~3 000 a turn
  max_range: 1000            # m: a finite reading beyond it is no 2D lidar's
  max_scan_duration: 1.0     # s from first to last beam: every 2D lidar turns at >= 1 Hz

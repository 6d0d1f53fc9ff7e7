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

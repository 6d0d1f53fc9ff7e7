# deploy/docker-compose.yml: mounted read-only at /opt/sensornet/etc/sensornet/compose/.
# Keys not shown take the defaults documented in ../sim-robot.yaml.
robot_id: robot
log_level: info
world:
  carmen: /data/carmen/intel-corrected.log.gz   # the repository's data/ mounted at /data
  resolution: 0.05
path:
  trajectory: carmen
realtime: true
wait_for_reader: 30.0        # containers start in any order: wait longer for robot_node
dds:
  vendor: cyclonedds
  domain: 0
  loopback: false            # containers on the compose network: real UDP on eth0
  peers: [172.28.0.10, 172.28.0.11, 172.28.0.12]   # fusion, robot, sim-robot: unicast discovery

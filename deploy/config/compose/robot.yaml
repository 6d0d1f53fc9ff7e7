# deploy/docker-compose.yml: mounted read-only at /opt/sensornet/etc/sensornet/compose/.
# Keys not shown take the defaults documented in ../robot.yaml.
log_level: info
live:
  robot_id: robot
dds:
  vendor: fastdds
  domain: 0
  loopback: false            # containers on the compose network: real UDP on eth0
  peers: [172.28.0.10, 172.28.0.11, 172.28.0.12]   # fusion, robot, sim-robot: unicast discovery
backend:
  enabled: false             # FastSLAM, as deploy/demo.sh runs it (deploy/lib/topology.sh: why)

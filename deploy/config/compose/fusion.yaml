# deploy/docker-compose.yml: mounted read-only at /opt/sensornet/etc/sensornet/compose/.
# Keys not shown take the defaults documented in ../fusion.yaml.
log_level: info
server:
  robot_id: robot
  output_dir: /var/lib/sensornet/map   # global.pgm/.yaml/.png (a named volume)
dds:
  vendor: fastdds
  domain: 0
  loopback: false            # containers on the compose network: real UDP on eth0
  peers: [172.28.0.10, 172.28.0.11, 172.28.0.12]   # fusion, robot, sim-robot: unicast discovery

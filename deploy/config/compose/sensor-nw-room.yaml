# deploy/docker-compose.yml: mounted read-only at /opt/sensornet/etc/sensornet/compose/.
# Keys not shown take the defaults documented in ../sensor-sim.yaml.
node_id: nw-room
log_level: info
source:
  type: sim
  sim:
    world:
      carmen: /data/carmen/intel-corrected.log.gz   # the repository's data/ mounted at /data
      resolution: 0.05
    model: urg04lx
    pose: [-10.08, 0.98, 0.29]   # true pose (deploy/scenarios/intel-20.yaml's nw-room)
    seed: 1
    realtime: true
dds:
  vendor: fastdds
  domain: 0
  loopback: false            # containers on the compose network: real UDP on eth0
  peers: [172.28.0.10, 172.28.0.11, 172.28.0.12]   # fusion, robot, sim-robot: unicast discovery

# The demo topology in containers, one image (deploy/docker/Dockerfile), the role chosen
# by the command: fusion_server, robot_node fed by the simulated robot driving the Intel
# lab, four simulated URG-04LX sensor units (two on Fast DDS, two on Cyclone DDS), and
# sensornet-bridge: http://localhost:8765/ in a browser, ws://localhost:8765 in Foxglove.
#
#   docker-compose -f deploy/docker-compose.yml up --build
#   docker-compose -f deploy/docker-compose.yml down        (-v also drops fusion's state)
#
# Configs: deploy/config/ mounted read-only over the image's /opt/sensornet/etc/sensornet;
# the compose ones are in deploy/config/compose/ (loopback: false, vendor per node).
# World data: the repository's data/ (data/README.md), or $SENSORNET_DATA, mounted
# read-only at /data.
#
# DDS between containers: every node has its own network namespace on the bridge network
# below, with a fixed address (real UDP, loopback: false). Discovery is unicast to the
# peers 172.28.0.10-12 (fusion, robot, sim-robot) listed in every config, so it works
# where the bridge drops multicast: a node listed by one side is enough for the two to
# find each other (the sensors list the core, the core learns the sensors from them).
# Fast DDS with peers announces itself to them only; Cyclone also keeps multicast. A new
# sensor: a config in config/compose/ and a service with the next free address. Shared memory (dds-notes.md): Fast DDS uses its
# SHM transport only with participants it believes are on its own host, which it decides
# from the host's IP addresses; on this bridge network each container has its own
# address and its own /dev/shm (ipc private, Docker's default), so Fast DDS talks UDP and
# never tries SHM across containers. Do not switch a service to `network_mode: host`
# without also giving it `ipc: host`: it would then share the host's addresses but not
# its /dev/shm, and Fast DDS would send to segments the others cannot see (0 matches).
#
# Health checks: process liveness (pgrep, running or sleeping, not stopped or zombie);
# the nodes have no status endpoint of their own yet (their NodeStatus is on DDS).

x-node: &node
  image: sensornet:latest
  build:
    context: ..
    dockerfile: deploy/docker/Dockerfile
  restart: on-failure
  networks: [sensornet]
  volumes:
    - ./config:/opt/sensornet/etc/sensornet:ro
    - ${SENSORNET_DATA:-../data}:/data:ro

x-health: &health
  interval: 10s
  timeout: 5s
  retries: 3
  start_period: 60s

services:
  fusion:
    <<: *node
    command: [fusion, --config, /opt/sensornet/etc/sensornet/compose/fusion.yaml]
    # estimates, maps (--state-dir /var/lib/sensornet/fusion) and the global map
    # (/var/lib/sensornet/map): kept across restarts in a named volume
    volumes:
      - ./config:/opt/sensornet/etc/sensornet:ro
      - fusion-state:/var/lib/sensornet
    stop_grace_period: 30s   # SIGTERM: it writes its state and the map files, then exits
    networks:
      sensornet: {ipv4_address: 172.28.0.10}
    healthcheck:
      <<: *health
      test: [CMD, pgrep, -r, "R,S,D", -f, "^/opt/sensornet/bin/fusion_server "]

  robot:
    <<: *node
    command: [robot, --config, /opt/sensornet/etc/sensornet/compose/robot.yaml, --quiet]
    networks:
      sensornet: {ipv4_address: 172.28.0.11}
    healthcheck:
      <<: *health
      test: [CMD, pgrep, -r, "R,S,D", -f, "^/opt/sensornet/bin/robot_node "]

  sim-robot:
    <<: *node
    command: [sim-robot, --config, /opt/sensornet/etc/sensornet/compose/sim-robot.yaml]
    depends_on: [robot, fusion]
    networks:
      sensornet: {ipv4_address: 172.28.0.12}
    healthcheck:
      <<: *health
      test: [CMD, pgrep, -r, "R,S,D", -f, "^/opt/sensornet/bin/sensornet-sim-robot "]

  # The live view (docs/foxglove.md), published on the host's port 8765. It lists every node
  # as a peer: with unicast discovery, a Fast DDS participant finds only those it or they
  # list.
  bridge:
    <<: *node
    command: [sensornet-bridge, --address, 0.0.0.0, --port, "8765", --dds, fastdds,
              --peer, 172.28.0.10, --peer, 172.28.0.11, --peer, 172.28.0.12,
              --peer, 172.28.0.21, --peer, 172.28.0.22, --peer, 172.28.0.23,
              --peer, 172.28.0.24]
    ports: ["8765:8765"]
    depends_on: [fusion]
    networks:
      sensornet: {ipv4_address: 172.28.0.13}
    healthcheck:
      <<: *health
      test: [CMD, pgrep, -r, "R,S,D", -f, "^sensornet-bridge "]

  # Fast DDS sensors
  sensor-nw-room:
    <<: *node
    command: [sensor, --config, /opt/sensornet/etc/sensornet/compose/sensor-nw-room.yaml]
    networks:
      sensornet: {ipv4_address: 172.28.0.21}
    healthcheck: &sensor-health
      <<: *health
      test: [CMD, pgrep, -r, "R,S,D", -f, "^/opt/sensornet/bin/sensor_node "]

  sensor-n-corridor:
    <<: *node
    command: [sensor, --config, /opt/sensornet/etc/sensornet/compose/sensor-n-corridor.yaml]
    networks:
      sensornet: {ipv4_address: 172.28.0.22}
    healthcheck: *sensor-health

  # Cyclone DDS sensors
  sensor-inner-nw:
    <<: *node
    command: [sensor, --config, /opt/sensornet/etc/sensornet/compose/sensor-inner-nw.yaml]
    networks:
      sensornet: {ipv4_address: 172.28.0.23}
    healthcheck: *sensor-health

  sensor-e-corridor:
    <<: *node
    command: [sensor, --config, /opt/sensornet/etc/sensornet/compose/sensor-e-corridor.yaml]
    networks:
      sensornet: {ipv4_address: 172.28.0.24}
    healthcheck: *sensor-health

networks:
  sensornet:
    driver: bridge
    ipam:
      config:
        - subnet: 172.28.0.0/24

volumes:
  fusion-state:

# A template for sensornet-scenario --generate: the Freiburg building 079 (a long corridor
# with offices on both sides), from the raw benchmark log mapped at robot_node's optimised
# poses (data/carmen/freiburg-079-corrected.log.gz, provenance in data/README.md), and
# that trajectory for the robot; no sensors, which --generate places:
#   sensornet-scenario deploy/scenarios/templates/freiburg-079.yaml --generate NEW.yaml \
#     --sensors 14 --seed 1
# Keys as in ../rooms-loop.yaml. Paths are relative to this file: ../../../data is the
# repository's data/ (data/README.md).

name: freiburg-079

world:
  carmen: ../../../data/carmen/freiburg-079-corrected.log.gz
  resolution: 0.05

robot:
  trajectory: carmen
  lidar: utm30lx
  seed: 1

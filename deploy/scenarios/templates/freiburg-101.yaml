# A template for sensornet-scenario --generate: the Freiburg building 101 (its corrected
# CARMEN log mapped at its reference poses) and the log's own path for the robot; no
# sensors, which --generate places:
#   sensornet-scenario deploy/scenarios/templates/freiburg-101.yaml --generate NEW.yaml \
#     --sensors 12 --seed 1
# Keys as in ../rooms-loop.yaml. Paths are relative to this file: ../../../data is the
# repository's data/ (data/README.md).

name: freiburg-101

world:
  carmen: ../../../data/carmen/freiburg-101-corrected.log.gz
  resolution: 0.05

robot:
  trajectory: carmen
  lidar: utm30lx
  seed: 1

# A template for sensornet-scenario --generate: the Örebro building (its corrected
# CARMEN log mapped at its reference poses) and the log's own path for the robot; no
# sensors, which --generate places:
#   sensornet-scenario deploy/scenarios/templates/orebro.yaml --generate NEW.yaml \
#     --sensors 12 --seed 1
# Keys as in ../rooms-loop.yaml. Paths are relative to this file: ../../../data is the
# repository's data/ (data/README.md).

name: orebro

world:
  carmen: ../../../data/carmen/orebro-corrected.log.gz
  resolution: 0.05

robot:
  trajectory: carmen
  unordered_stamps: by_index   # the corrected log's FLASER stamps all repeat
  lidar: utm30lx
  seed: 1

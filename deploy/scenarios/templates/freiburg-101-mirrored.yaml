# A template for sensornet-scenario --generate: The Freiburg building 101 beside its own mirror image
# (world.mirror), a building whose two wings repeat each other, as symmetric floor plans
# do. The robot follows the log's path through the original wing only, so the sensors are
# placed there; they are registered against the whole true world (both wings perfectly
# mapped, run.register_against_world), so every view the mirror repeats has a look-alike
# in the other wing. The right answer for such a sensor is its true pose or none:
#   sensornet-scenario deploy/scenarios/templates/freiburg-101-mirrored.yaml --generate NEW.yaml \
#     --sensors 12 --seed 1
# Keys as in ../rooms-loop.yaml. Paths are relative to this file: ../../../data is the
# repository's data/ (data/README.md).

name: freiburg-101-mirrored

world:
  carmen: ../../../data/carmen/freiburg-101-corrected.log.gz
  resolution: 0.05
  mirror: true

robot:
  trajectory: carmen
  lidar: utm30lx
  seed: 1

run:
  register_against_world: true

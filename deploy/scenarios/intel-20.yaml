# The Intel Research Lab (Seattle) as a ground-truth world, with 20 URG-04LX sensors
# mounted where a person would put them (0.2-0.3 m off a wall, in corners, beside
# doorways), spread over the whole building, and no initial guesses: the system has to
# find every sensor from scratch. The robot (UTM-30LX) follows the log's reference
# trajectory (~500 m), which passes within 3 m of every sensor.
#
# Keys as in rooms-loop.yaml (which documents each one). Paths are relative to this file:
# the repository sits beside /work/shared, so ../../../shared/data is the shared data.

name: intel-20

world:
  carmen: ../../../shared/data/carmen/intel-corrected.log.gz   # mapped at its reference poses
  resolution: 0.05

robot:
  trajectory: carmen         # the world's log: its FLASER poses at their timestamps
  lidar: utm30lx
  seed: 1

sensors:
  # Chosen by scoring candidates 0.15-0.3 m from walls near the trajectory by their
  # simulated scans (returns within 4.5 m), then picked by hand for spread: north rooms,
  # north-east hall, east rooms, south rooms, west rooms and the inner offices. Each sees
  # 390-680 of its 683 beams return within 4.5 m. tests/scenario checks them.
  - {id: nw-room, model: urg04lx, pose: [-10.08, 0.98, 0.54]}      # corner, north-west room
  - {id: n-room-w, model: urg04lx, pose: [-4.98, 4.88, 2.87]}      # corner, north rooms
  - {id: n-room-e, model: urg04lx, pose: [4.62, 5.48, -2.01]}      # wall, north rooms
  - {id: n-corridor, model: urg04lx, pose: [1.32, 1.58, 3.14]}     # corner, north corridor
  - {id: ne-hall, model: urg04lx, pose: [10.02, 0.38, 1.05]}       # wall, north-east hall
  - {id: e-room-n, model: urg04lx, pose: [17.68, -5.62, 1.40]}     # wall, east rooms
  - {id: e-corridor, model: urg04lx, pose: [14.07, -8.18, -0.14]}  # corner, east side
  - {id: e-room-s, model: urg04lx, pose: [18.13, -12.67, -1.91]}   # corner, east rooms
  - {id: se-corner, model: urg04lx, pose: [13.93, -20.02, -2.36]}  # corner, south-east
  - {id: s-room-e, model: urg04lx, pose: [9.43, -22.27, 1.57]}     # corner, south rooms
  - {id: s-room-w, model: urg04lx, pose: [4.18, -22.43, 1.31]}     # corner, south rooms
  - {id: s-corridor, model: urg04lx, pose: [5.22, -18.23, -2.77]}  # wall, south corridor
  - {id: sw-room, model: urg04lx, pose: [-4.23, -22.57, -0.96]}    # wall by a doorway, south-west
  - {id: w-room-s, model: urg04lx, pose: [-9.33, -18.23, 1.40]}    # corner, west rooms
  - {id: w-room-m, model: urg04lx, pose: [-9.18, -12.97, -1.61]}   # wall, west rooms
  - {id: w-room-n, model: urg04lx, pose: [-9.93, -6.68, -0.09]}    # corner, west rooms
  - {id: inner-ne, model: urg04lx, pose: [5.82, -1.42, 0.0]}       # corner, inner offices
  - {id: inner-e, model: urg04lx, pose: [7.62, -5.70, 1.31]}       # corner, inner offices
  - {id: inner-w, model: urg04lx, pose: [-1.11, -11.73, 3.05]}     # wall by a doorway, inner west
  - {id: inner-nw, model: urg04lx, pose: [-0.32, -2.17, 0.0]}      # wall by a doorway, inner north-west

run:
  sensor_scan_period_s: 0.5  # see rooms-loop.yaml
  registration_period_s: 10.0
  robot_particles: 30

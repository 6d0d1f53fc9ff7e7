# The Intel Research Lab (Seattle) as a ground-truth world, with 20 URG-04LX sensors
# mounted where a person would put them (0.15-0.3 m off a wall, in corners, by the jambs
# of openings), spread over the whole building, and no initial guesses: the system has
# to find every sensor from scratch. The robot (UTM-30LX) follows the log's reference
# trajectory (~500 m), which passes within 3 m of every sensor.
#
# Keys as in rooms-loop.yaml (which documents each one). Paths are relative to this file:
# ../../data is the repository's data/ (data/README.md).

name: intel-20

world:
  carmen: ../../data/carmen/intel-corrected.log.gz   # mapped at its reference poses
  resolution: 0.05

robot:
  trajectory: carmen         # the world's log: its FLASER poses at their timestamps
  lidar: utm30lx
  seed: 1

sensors:
  # Chosen by scoring candidates 0.15-0.3 m from walls and within 3 m of the trajectory by
  # their simulated scans (returns within 4.5 m), then picked by hand for spread: north
  # rooms, north-east hall, east rooms, south rooms, west rooms and the inner offices. Each
  # faces away from its wall (or corner), within 30 deg, and sees 390-680 of its 683 beams
  # return within 4.5 m. tests/scenario checks clearance, returns and the trajectory.
  - {id: nw-room, model: urg04lx, pose: [-10.08, 0.98, 0.29]}        # corner, north-west room
  - {id: n-room-w, model: urg04lx, pose: [-4.98, 4.88, -2.69]}       # corner, north rooms
  - {id: n-room-e, model: urg04lx, pose: [4.62, 5.48, -1.68]}        # wall, north rooms
  - {id: n-corridor, model: urg04lx, pose: [1.32, 1.58, 2.98]}       # jamb of an opening, north corridor
  - {id: ne-hall, model: urg04lx, pose: [10.02, 0.38, 1.02]}         # wall, north-east hall
  - {id: e-room-n, model: urg04lx, pose: [17.68, -5.62, 1.73]}       # wall, east rooms
  - {id: e-corridor, model: urg04lx, pose: [14.07, -8.18, 0.09]}     # end of a wall (jamb), east corridor
  - {id: e-room-s, model: urg04lx, pose: [18.13, -12.67, -2.05]}     # corner, east rooms
  - {id: se-corner, model: urg04lx, pose: [13.93, -20.02, -2.47]}    # corner, south-east
  - {id: s-room-e, model: urg04lx, pose: [9.43, -22.27, 1.56]}       # corner, south rooms
  - {id: s-room-w, model: urg04lx, pose: [4.18, -22.43, 1.74]}       # corner, south rooms
  - {id: s-corridor, model: urg04lx, pose: [5.22, -18.23, -2.53]}    # wall, south corridor
  - {id: sw-room, model: urg04lx, pose: [-4.23, -22.80, 1.57]}       # wall, south-west rooms
  - {id: w-room-s, model: urg04lx, pose: [-9.33, -18.23, 1.37]}      # corner, west rooms
  - {id: w-room-m, model: urg04lx, pose: [-9.18, -12.97, -1.75]}     # wall, west rooms
  - {id: w-room-n, model: urg04lx, pose: [-9.93, -6.68, -0.03]}      # corner, west rooms
  - {id: inner-ne, model: urg04lx, pose: [5.82, -1.42, -0.09]}       # corner, inner offices
  - {id: inner-e, model: urg04lx, pose: [7.62, -5.70, 1.22]}         # corner, inner offices
  - {id: inner-w, model: urg04lx, pose: [-1.11, -11.73, 3.10]}       # wall, inner corridor
  - {id: inner-nw, model: urg04lx, pose: [-0.32, -2.17, -0.09]}      # wall, inner office

run:
  sensor_scan_period_s: 0.5  # see rooms-loop.yaml
  registration_period_s: 10.0
  robot_particles: 30

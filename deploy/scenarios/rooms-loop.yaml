# The original experiment (docs: background.md): four URG-04LX sensors around a loop of
# rooms about 8 m x 6.5 m, rough initial guesses 0.07-0.51 m off, a robot with a UTM-30LX
# driving the loop once and on into the first room again (the revisit that FastSLAM alone
# failed to close).
#
# Every key a scenario may have is shown; `run:` shows the runner's defaults. Unknown keys
# and impossible poses (outside the world, inside a wall, in unknown space) are errors
# naming the key or the sensor. Paths are relative to this file's directory. Poses are
# [x, y, theta] in the world frame: metres, radians (counter-clockwise, 0 = +x).
# `sensornet-scenario FILE --generate NEW.yaml --sensors N --seed S` writes a scenario on
# FILE's world and path with N sensors placed as a person would mount them (FILE's own
# sensors may then be left out).

name: rooms-loop

world:
  # The generated loop of rooms (sensornet-world --rooms-loop --name rooms-loop; a test
  # checks the committed files are what it produces). Four L-shaped rooms around a central
  # block, 0.9 m doorways on the robot's lane, some furniture. Alternatively
  # {carmen: LOG, resolution: 0.05}: a corrected CARMEN log mapped at its reference poses.
  yaml: worlds/rooms-loop.yaml
  image: worlds/rooms-loop.pgm   # optional; must be the image the YAML names

robot:
  # The lane runs down the middle of the corridors: y = -0.4 (north), x = 7.3 (east),
  # y = -5.6 (south), x = 0.8 (west). Clockwise from the north-west room, round the loop,
  # and on through the first room again to (3.0, -0.4). ~27 m, ~1 min at 0.5 m/s.
  waypoints: [[0.8, -1.6], [0.8, -0.4], [7.3, -0.4], [7.3, -5.6], [0.8, -5.6], [0.8, -0.4],
              [3.0, -0.4]]
  # trajectory: carmen       # instead of waypoints: the world's CARMEN log's reference path
  # unordered_stamps: skip   # with trajectory: poses whose stamps do not increase are
  #                          # dropped (skip) or all kept in file order (by_index)
  speed: 0.5                 # m/s along the legs (a Pioneer 3-DX manages 1.2)
  max_angular_rate: 1.0      # rad/s turning on the spot at each waypoint
  # initial_heading: 1.571   # rad at the first waypoint; default: facing the second
  lidar: utm30lx             # utm30lx (270 deg, 30 m, 25 ms) | urg04lx (240 deg, 5.6 m, 100 ms)
  seed: 1                    # lidar and odometry noise
  odometry_noise:            # robot_sim::OdometryNoise (Probabilistic Robotics table 5.6), per
                             # 50 Hz odometry increment; these are its defaults
    alpha1: 0.02             # rad^2 per rad^2 of rotation
    alpha2: 0.01             # rad^2 per m^2 of translation
    alpha3: 0.02             # m^2 per m^2 of translation
    alpha4: 0.001            # m^2 per rad^2 of rotation
    scale_error: 0.0         # systematic: measured translation = (1 + this) x true
    heading_drift: 0.0       # systematic: rad of extra rotation per m

sensors:
  # One per room, 0.3 m off the walls near the published positions, facing into the room.
  # Guess errors as in the original table: 0.500, 0.511, 0.443, 0.070 m; headings 8, -6,
  # 10, -4 deg off.
  - {id: s0, model: urg04lx, pose: [0.0, -0.5, -0.35], guess: [0.3, -0.1, -0.21]}
  - {id: s1, model: urg04lx, pose: [8.1, 0.5, -2.36], guess: [7.74, 0.138, -2.465]}
  - {id: s2, model: urg04lx, pose: [8.1, -6.4, 2.36], guess: [7.85, -6.034, 2.534]}
  - {id: s3, model: urg04lx, pose: [0.0, -5.9, 0.35], guess: [0.05, -5.949, 0.28]}

run:                         # the runner's knobs (these are the defaults)
  sensor_scan_period_s: 0.5  # each sensor scans every 0.5 s of simulated time (the device
                             # could do 0.1 s; static sensors gain little, and it keeps runs fast)
  registration_period_s: 10.0  # register the sensors against the robot's map this often
  robot_particles: 30        # grid FastSLAM particles (the original used 30)
  # end_time_s: 60           # stop after this many simulated seconds (default: path's end)
  # max_wall_time_s: 600     # stop after this many wall seconds (default: no limit)
  register_against_world: false  # diagnostic: register against the true world, not the SLAM map
  robot_uses_sensor_maps: false  # FastSLAM also weighs particles by the locked sensors' maps
  robot_backend: false       # the robot maps with robot_node's back end (--backend on) instead
  robot_loop_closure: true   # with robot_backend: false = its back end closes no loop
  joint_graph: false         # with robot_backend: at the end, the back end's graph with the
                             # locked sensors in it, solved (fusion/joint_graph.hpp)

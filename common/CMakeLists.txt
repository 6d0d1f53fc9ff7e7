# The shared layer, bottom up. Every library: <name>/{include/sensornet/<name>/, src/},
# target sensornet_<name>, namespace sensornet::<name>, tests in tests/<name>/.
# None of them includes a DDS header except dds/ (and app/, which links it).
add_subdirectory(geometry)
add_subdirectory(parallel)
add_subdirectory(messages)
add_subdirectory(io)
add_subdirectory(dds)
add_subdirectory(config)
add_subdirectory(validation)
add_subdirectory(app)
add_subdirectory(mapping)
add_subdirectory(lidar)
add_subdirectory(logs)
add_subdirectory(sim)
add_subdirectory(worlds)
add_subdirectory(robot_sim)
if(NOT SENSORNET_SENSOR_ONLY)  # sensor_node links neither (no zstd, lz4 on a Pi's link line)
  add_subdirectory(mcap)
  add_subdirectory(recording)
  add_subdirectory(viz)  # the ROS 2 / Foxglove visualisation channels (docs/foxglove.md)
  add_subdirectory(pose_graph)  # Ceres; the Pi build does not need it
  # Registration (no DDS): global search, then ICP refinement; PCL's as an optional backend
  # (PCL is looked for only here, so the Pi build never looks for it).
  add_subdirectory(registration)
endif()

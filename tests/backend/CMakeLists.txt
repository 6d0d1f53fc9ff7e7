# The SLAM back end (robot_node/backend): loop closure on a drifting loop through the
# rooms-loop building, a forced false closure, determinism, options validation.
sensornet_test(backend_test loop_world.cpp loop_closure_test.cpp options_test.cpp)
target_link_libraries(backend_test PRIVATE sensornet_backend sensornet_sim sensornet_worlds
  sensornet_geometry)

# sensornet_scenario_worlds: generated worlds (plain grids, no I/O), for sensornet-world and
# the scenario library.
add_library(sensornet_scenario_worlds STATIC src/rooms_loop_world.cpp)
target_include_directories(sensornet_scenario_worlds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_scenario_worlds PUBLIC sensornet_messages)
sensornet_warnings(sensornet_scenario_worlds)

# sensornet_scenario_spec: a scenario file (world, robot, sensors, run knobs), read and checked,
# and the world it names. Map files through sensornet_mapfiles (no OpenCV).
add_library(sensornet_scenario_spec STATIC src/scenario_spec.cpp)
target_include_directories(sensornet_scenario_spec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_scenario_spec
  PUBLIC sensornet_scenario_worlds sensornet_config sensornet_sim sensornet_sim_robot
  PRIVATE sensornet_worlds sensornet_mapfiles yaml-cpp)
sensornet_warnings(sensornet_scenario_spec)

# sensornet_scenario_worlds: generated worlds (plain grids, no I/O), for sensornet-world and
# the scenario library.
add_library(sensornet_scenario_worlds STATIC src/rooms_loop_world.cpp)
target_include_directories(sensornet_scenario_worlds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_scenario_worlds PUBLIC sensornet_messages)
sensornet_warnings(sensornet_scenario_worlds)

# sensornet_sim_robot: the sensornet-sim-robot application (options from YAML, the
# simulated robot of sensornet_robot_sim publishing over DDS), shared by the binary and its
# tests.
add_library(sensornet_sim_robot STATIC src/sim_robot_options.cpp src/sim_robot_node.cpp)
target_include_directories(sensornet_sim_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_sim_robot PUBLIC sensornet_robot_sim sensornet_config sensornet_app
  sensornet_dds sensornet_worlds spdlog::spdlog)
sensornet_warnings(sensornet_sim_robot)

add_executable(sensornet-sim-robot main.cpp)
target_link_libraries(sensornet-sim-robot PRIVATE sensornet_sim_robot sensornet_app CLI11::CLI11)
sensornet_warnings(sensornet-sim-robot)
install(TARGETS sensornet-sim-robot RUNTIME DESTINATION bin)

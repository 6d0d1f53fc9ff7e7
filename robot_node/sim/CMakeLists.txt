# sensornet_sim_robot: the simulated robot (path, noisy odometry, lidar scans). No DDS:
# the tests and the scenario runner use it in-process, the node below over DDS.
add_library(sensornet_sim_robot STATIC src/simulated_robot.cpp src/carmen_trajectory.cpp)
target_include_directories(sensornet_sim_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_sim_robot PUBLIC sensornet_sim sensornet_messages
  PRIVATE sensornet_logs)
sensornet_warnings(sensornet_sim_robot)

# The node's options (YAML) and application (DDS), shared by the binary and its tests.
add_library(sensornet_sim_robot_node STATIC sim_robot_options.cpp sim_robot_node.cpp)
target_include_directories(sensornet_sim_robot_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sensornet_sim_robot_node PUBLIC sensornet_sim_robot sensornet_config sensornet_app
  sensornet_dds sensornet_worlds spdlog::spdlog)
sensornet_warnings(sensornet_sim_robot_node)

add_executable(sensornet-sim-robot sim_robot_main.cpp)
target_link_libraries(sensornet-sim-robot PRIVATE sensornet_sim_robot_node sensornet_app
  CLI11::CLI11)
sensornet_warnings(sensornet-sim-robot)
install(TARGETS sensornet-sim-robot RUNTIME DESTINATION bin)

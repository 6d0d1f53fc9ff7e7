# sensornet_sim_robot: the simulated robot (path, noisy odometry, lidar scans). No DDS:
# the tests and the scenario runner use it in-process, the node below over DDS.
add_library(sensornet_sim_robot STATIC src/simulated_robot.cpp src/carmen_trajectory.cpp)
target_include_directories(sensornet_sim_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_sim_robot PUBLIC sensornet_sim sensornet_messages
  PRIVATE sensornet_logs)
sensornet_warnings(sensornet_sim_robot)

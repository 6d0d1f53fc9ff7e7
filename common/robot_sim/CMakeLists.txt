# sensornet_robot_sim: the simulated robot (a path driven like a differential drive, noisy
# odometry, lidar scans in a world). No DDS: the tests and the scenario runner run it
# in-process, sensornet-sim-robot (tools/sim_robot) over DDS.
add_library(sensornet_robot_sim STATIC src/simulated_robot.cpp src/carmen_trajectory.cpp)
target_include_directories(sensornet_robot_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_robot_sim PUBLIC sensornet_sim sensornet_messages
  PRIVATE sensornet_logs)
sensornet_warnings(sensornet_robot_sim)

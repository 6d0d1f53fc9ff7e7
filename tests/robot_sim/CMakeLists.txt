# The simulated robot (common/robot_sim): odometry noise statistics, paths, scans and
# distortion, the CARMEN reference trajectory.
sensornet_test(robot_sim_test simulated_robot_test.cpp)
target_link_libraries(robot_sim_test PRIVATE sensornet_robot_sim)

sensornet_test(robot_sim_carmen_test carmen_trajectory_test.cpp)
target_link_libraries(robot_sim_carmen_test PRIVATE sensornet_robot_sim sensornet_logs sensornet_worlds)
target_compile_definitions(robot_sim_carmen_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")

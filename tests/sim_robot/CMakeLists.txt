# The simulated robot: odometry noise statistics, paths, scans and distortion, the
# CARMEN reference trajectory, the node's YAML, and the node over DDS.
sensornet_test(sim_robot_test simulated_robot_test.cpp)
target_link_libraries(sim_robot_test PRIVATE sensornet_sim_robot)

sensornet_test(sim_robot_carmen_test carmen_trajectory_test.cpp)
target_link_libraries(sim_robot_carmen_test PRIVATE sensornet_sim_robot sensornet_logs sensornet_worlds)
target_compile_definitions(sim_robot_carmen_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")

sensornet_test(sim_robot_options_test options_test.cpp)
target_link_libraries(sim_robot_options_test PRIVATE sensornet_sim_robot_node)
target_compile_definitions(sim_robot_options_test PRIVATE
  SENSORNET_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config"
  SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")

sensornet_test(sim_robot_dds_test sim_robot_dds_test.cpp)
target_compile_definitions(sim_robot_dds_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}"
  SENSORNET_SIM_ROBOT="$<TARGET_FILE:sensornet-sim-robot>")
add_dependencies(sim_robot_dds_test sensornet-sim-robot)

sensornet_cli_tests(sensornet-sim-robot)

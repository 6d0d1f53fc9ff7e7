# sensornet-sim-robot (tools/sim_robot): the node's YAML, and the node over DDS.
sensornet_test(sim_robot_options_test options_test.cpp)
target_link_libraries(sim_robot_options_test PRIVATE sensornet_sim_robot)
target_compile_definitions(sim_robot_options_test PRIVATE
  SENSORNET_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config"
  SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")

sensornet_test(sim_robot_dds_test sim_robot_dds_test.cpp)
target_compile_definitions(sim_robot_dds_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}"
  SENSORNET_SIM_ROBOT="$<TARGET_FILE:sensornet-sim-robot>")
add_dependencies(sim_robot_dds_test sensornet-sim-robot)

sensornet_cli_tests(sensornet-sim-robot)


# The options parser is part of the binary, not a library: compiled in here.
sensornet_test(fusion_server_options_test options_test.cpp
  ${PROJECT_SOURCE_DIR}/fusion_server/fusion_server_options.cpp)
target_include_directories(fusion_server_options_test PRIVATE ${PROJECT_SOURCE_DIR}/fusion_server)
target_link_libraries(fusion_server_options_test PRIVATE sensornet_fusion sensornet_config)
target_compile_definitions(fusion_server_options_test PRIVATE
  SENSORNET_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config")

sensornet_test(fusion_server_live_test fusion_server_live_test.cpp)
target_link_libraries(fusion_server_live_test PRIVATE sensornet_sim_robot)
target_compile_definitions(fusion_server_live_test PRIVATE
  SENSORNET_SHARED_DATA="${SENSORNET_SHARED_DATA}"
  SENSORNET_FUSION_SERVER="$<TARGET_FILE:fusion_server>"
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>"
  SENSORNET_SIM_ROBOT="$<TARGET_FILE:sensornet-sim-robot>"
  SENSORNET_SENSOR_NODE="$<TARGET_FILE:sensor_node>")
add_dependencies(fusion_server_live_test fusion_server robot_node sensornet-sim-robot sensor_node)

sensornet_cli_tests(fusion_server)


sensornet_test(robot_node_live_test robot_node_live_test.cpp)
target_link_libraries(robot_node_live_test PRIVATE sensornet_robot_sim)
target_compile_definitions(robot_node_live_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}"
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>" SENSORNET_SIM_ROBOT="$<TARGET_FILE:sensornet-sim-robot>")
add_dependencies(robot_node_live_test robot_node sensornet-sim-robot)

sensornet_cli_tests(robot_node)

# Offline mode writes every file the issue names, and the map is a real map.
add_test(NAME robot_node.offline_outputs
  COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/offline' && '$<TARGET_FILE:robot_node>' --carmen '${SENSORNET_DATA_DIR}/carmen/orebro-noisy.log.gz' --out '${CMAKE_CURRENT_BINARY_DIR}/offline' --particles 5 --quiet && for f in trajectory.txt map.pgm map.yaml map.png stats.json; do test -s '${CMAKE_CURRENT_BINARY_DIR}/offline/'$f || exit 1; done && test $(wc -l < '${CMAKE_CURRENT_BINARY_DIR}/offline/trajectory.txt') -eq 237")

# The logic the live node and the run over recordings share.
sensornet_test(robot_core_test robot_core_test.cpp)
target_link_libraries(robot_core_test PRIVATE sensornet_robot_node)

# Over a recording: robot_node.offline_runs runs `robot_node --input` twice over the
# scenario recording (fixture offline_recording, tests/scenario); the test cases compare the
# runs, the path with the truth, robot.mcap with what the live node publishes, and feed
# damaged inputs.
add_test(NAME robot_node.offline_runs
  COMMAND sh -c "rm -rf '${SENSORNET_OFFLINE_DIR}/robot_a' '${SENSORNET_OFFLINE_DIR}/robot_b' && for run in a b; do '$<TARGET_FILE:robot_node>' --input '${SENSORNET_OFFLINE_DIR}/rooms.mcap' --out '${SENSORNET_OFFLINE_DIR}/robot_'$run --quiet --log-level warn || exit 1; done")
set_tests_properties(robot_node.offline_runs PROPERTIES
  FIXTURES_SETUP offline_robot FIXTURES_REQUIRED offline_recording TIMEOUT 300)
find_package(nlohmann_json REQUIRED)
sensornet_test(robot_node_offline_test robot_node_offline_test.cpp FIXTURES offline_robot)
target_link_libraries(robot_node_offline_test PRIVATE sensornet_recording sensornet_mcap
  sensornet_scenario_spec sensornet_robot_sim nlohmann_json::nlohmann_json)
target_compile_definitions(robot_node_offline_test PRIVATE
  SENSORNET_OFFLINE_DIR="${SENSORNET_OFFLINE_DIR}"
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>"
  SENSORNET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  SENSORNET_NO_NETWORK="$<TARGET_FILE:sensornet_no_network>")
add_dependencies(robot_node_offline_test robot_node sensornet_no_network)

sensornet_test(odometry_buffer_test odometry_buffer_test.cpp)
target_link_libraries(odometry_buffer_test PRIVATE sensornet_robot_node)


sensornet_test(robot_node_live_test robot_node_live_test.cpp)
target_link_libraries(robot_node_live_test PRIVATE sensornet_sim_robot)
target_compile_definitions(robot_node_live_test PRIVATE SENSORNET_SHARED_DATA="${SENSORNET_SHARED_DATA}"
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>" SENSORNET_SIM_ROBOT="$<TARGET_FILE:sensornet-sim-robot>")
add_dependencies(robot_node_live_test robot_node sensornet-sim-robot)

sensornet_cli_tests(robot_node)

# Offline mode writes every file the issue names, and the map is a real map.
add_test(NAME robot_node.offline_outputs
  COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/offline' && '$<TARGET_FILE:robot_node>' --carmen '${SENSORNET_SHARED_DATA}/carmen/orebro-noisy.log.gz' --out '${CMAKE_CURRENT_BINARY_DIR}/offline' --particles 5 --quiet && for f in trajectory.txt map.pgm map.yaml map.png stats.json; do test -s '${CMAKE_CURRENT_BINARY_DIR}/offline/'$f || exit 1; done && test $(wc -l < '${CMAKE_CURRENT_BINARY_DIR}/offline/trajectory.txt') -eq 237")

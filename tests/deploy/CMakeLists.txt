# Deployment checks (docs/deploy.md): the install layout, the compose file, the container
# image's runtime packages. Shell scripts; 77 = skipped (a tool is missing).
find_program(SENSORNET_BASH bash REQUIRED)

add_test(NAME deploy.install_layout
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/install_layout.sh
          ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
add_test(NAME deploy.compose_config
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/compose_config.sh ${CMAKE_SOURCE_DIR})
add_test(NAME deploy.runtime_packages
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/runtime_packages.sh ${CMAKE_SOURCE_DIR}
          $<TARGET_FILE:sensor_node> $<TARGET_FILE:robot_node> $<TARGET_FILE:fusion_server>
          $<TARGET_FILE:sensornet-sim-robot>)
set_tests_properties(deploy.install_layout deploy.compose_config deploy.runtime_packages
  PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS deploy)
# deploy.install_layout runs `cmake --install` of this build tree: every installed target
# must be built (as in `make test`).

# deploy.netns: deploy/netns/run.sh (the demo topology, one network namespace per node, on
# one bridge) with every fault on; ~2.5 min. Skipped (77) where `ip netns add` fails (not
# root). Its own namespaces and a leased DDS domain: safe beside other tests (ctest -j2).
add_test(NAME deploy.netns
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/netns_run.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(deploy.netns PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS deploy
  REQUIRED_FILES "$<TARGET_FILE:sensor_node>;$<TARGET_FILE:robot_node>;$<TARGET_FILE:fusion_server>;$<TARGET_FILE:sensornet-sim-robot>")

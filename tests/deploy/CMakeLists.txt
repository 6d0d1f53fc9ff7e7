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

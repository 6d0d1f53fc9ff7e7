# Deployment checks: the install layout. Shell scripts; 77 = skipped (a tool is missing).
find_program(SENSORNET_BASH bash REQUIRED)

add_test(NAME deploy.install_layout
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/install_layout.sh
          ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(deploy.install_layout
  PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS deploy)
# deploy.install_layout runs `cmake --install` of this build tree: every installed target
# must be built (as in `make test`).

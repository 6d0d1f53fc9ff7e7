# Repository checks (CI runs them through `make test`): no tracked file names a path outside
# the repository or of one machine; every C++ source is formatted; a copy of the tree with
# nothing beside it configures, builds and reads its own data/.
find_program(SENSORNET_BASH bash REQUIRED)
add_test(NAME repo.no_outside_paths
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/check_paths.sh ${PROJECT_SOURCE_DIR})
add_test(NAME repo.format
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
add_test(NAME repo.self_contained
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/self_contained.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/self-contained $<TARGET_FILE:sensornet-global-search-bench>)
set_tests_properties(repo.no_outside_paths repo.format PROPERTIES TIMEOUT 60 LABELS repo)
set_tests_properties(repo.self_contained PROPERTIES TIMEOUT 300 LABELS repo)

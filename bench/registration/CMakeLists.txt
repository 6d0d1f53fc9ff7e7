# Global search with no initial guess: ms per search, speed-up against the
# previous path in the same run, accuracy. Not a ctest except the --quick run.
add_executable(sensornet-global-search-bench global_search_bench.cpp)
target_link_libraries(sensornet-global-search-bench PRIVATE sensornet_registration
                      sensornet_sensor_node sensornet_sim sensornet_worlds sensornet_logs
                      CLI11::CLI11)
target_compile_definitions(sensornet-global-search-bench
                           PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")
sensornet_warnings(sensornet-global-search-bench)
if(SENSORNET_BUILD_TESTS)
  add_test(NAME bench.global_search_quick COMMAND sensornet-global-search-bench --quick)
  set_tests_properties(bench.global_search_quick PROPERTIES TIMEOUT 300)
endif()

# Whole registration of one sensor (fusion::Registrar: global search + ICP + sub-cell
# refinement + gate) against the issue's 20 ms target, for each available ICP backend.
add_executable(sensornet-registration-bench registration_bench.cpp)
target_link_libraries(sensornet-registration-bench PRIVATE sensornet_fusion
                      sensornet_sensor_node sensornet_sim sensornet_worlds sensornet_logs
                      CLI11::CLI11)
target_compile_definitions(sensornet-registration-bench
                           PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")
sensornet_warnings(sensornet-registration-bench)
if(SENSORNET_BUILD_TESTS)
  add_test(NAME bench.registration_quick COMMAND sensornet-registration-bench --quick)
  set_tests_properties(bench.registration_quick PROPERTIES TIMEOUT 300)
  add_test(NAME sensornet-registration-bench.version COMMAND sensornet-registration-bench --version)
  set_tests_properties(sensornet-registration-bench.version PROPERTIES PASS_REGULAR_EXPRESSION
                       "^sensornet ${PROJECT_VERSION}")
endif()

# sensornet-icp-bench: our ICP against PCL's ICP / point-to-plane ICP / GICP on the csm
# protocol (laserazosSM3, shared data). Built only when sensornet_registration_pcl is (PCL found).
if(NOT TARGET sensornet_registration_pcl)
  message(STATUS "sensornet_registration_pcl not built: sensornet-icp-bench (ICP vs PCL) is disabled")
  return()
endif()
add_executable(sensornet-icp-bench icp_bench.cpp)
target_link_libraries(sensornet-icp-bench PRIVATE sensornet_registration_pcl sensornet_testing
                      CLI11::CLI11)
target_compile_definitions(sensornet-icp-bench PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")
sensornet_warnings(sensornet-icp-bench)
if(SENSORNET_BUILD_TESTS)
  add_test(NAME bench.icp_quick COMMAND sensornet-icp-bench --quick)
  set_tests_properties(bench.icp_quick PROPERTIES TIMEOUT 300)
  add_test(NAME sensornet-icp-bench.version COMMAND sensornet-icp-bench --version)
  set_tests_properties(sensornet-icp-bench.version PROPERTIES PASS_REGULAR_EXPRESSION
                       "^sensornet ${PROJECT_VERSION}")
endif()

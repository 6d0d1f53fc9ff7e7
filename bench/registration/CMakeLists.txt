# Global search with no initial guess (issue 5): ms per search, speed-up against the
# previous path in the same run, accuracy. Not a ctest except the --quick run.
if(NOT SENSORNET_SHARED_DATA)
  if(EXISTS "${PROJECT_SOURCE_DIR}/../shared/data")
    set(SENSORNET_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")
  else()
    set(SENSORNET_SHARED_DATA "/work/shared/data")
  endif()
endif()
add_executable(sensornet-global-search-bench global_search_bench.cpp)
target_link_libraries(sensornet-global-search-bench PRIVATE sensornet_global_search
                      sensornet_sensor_core sensornet_sim sensornet_worlds sensornet_logs
                      CLI11::CLI11)
target_compile_definitions(sensornet-global-search-bench
                           PRIVATE SENSORNET_SHARED_DATA="${SENSORNET_SHARED_DATA}")
sensornet_warnings(sensornet-global-search-bench)
if(SENSORNET_BUILD_TESTS)
  add_test(NAME bench.global_search_quick COMMAND sensornet-global-search-bench --quick)
  set_tests_properties(bench.global_search_quick PROPERTIES TIMEOUT 300)
endif()

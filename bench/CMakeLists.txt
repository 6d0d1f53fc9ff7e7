# Benchmarks: opt-in (not ctest tests, except a --quick run that keeps them building
# and running). Each prints its figures as ratios against a baseline measured in
# the same run; docs/benchmarks.md records them with the command.

add_executable(sensornet-dds-bench dds/dds_bench.cpp)
target_link_libraries(sensornet-dds-bench PRIVATE sensornet_testing CLI11::CLI11)
sensornet_warnings(sensornet-dds-bench)
# --security makes its PKIs with sensornet-pki (--pki overrides the path).
target_compile_definitions(sensornet-dds-bench PRIVATE SENSORNET_PKI="$<TARGET_FILE:sensornet-pki>")
add_dependencies(sensornet-dds-bench sensornet-pki)
# GCC 12's flow analysis, with the sanitizers' instrumentation inlined, reports libstdc++'s
# own <regex> internals here as maybe uninitialised; the warning stays on everywhere else.
if(SENSORNET_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(sensornet-dds-bench PRIVATE -Wno-maybe-uninitialized)
endif()
if(SENSORNET_BUILD_TESTS)
  add_test(NAME bench.dds_quick COMMAND sensornet-dds-bench --quick)
  set_tests_properties(bench.dds_quick PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  # The security table's path (PKIs, secured pairs per vendor) keeps building and running.
  add_test(NAME bench.dds_security_quick COMMAND sensornet-dds-bench --quick --security)
  set_tests_properties(bench.dds_security_quick PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# Map delivery under packet loss (bench/dds/loss_bench.sh runs it in network namespaces).
add_executable(sensornet-dds-loss-bench dds/loss_bench.cpp)
target_link_libraries(sensornet-dds-loss-bench PRIVATE sensornet_testing CLI11::CLI11)
sensornet_warnings(sensornet-dds-loss-bench)

add_subdirectory(mapping)
add_subdirectory(record)
add_subdirectory(ws_libs)
add_subdirectory(slam)
add_subdirectory(registration)

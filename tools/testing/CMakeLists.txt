# sensornet_testing: the harness tests and benchmarks share: a DDS domain of its own per
# process (so runs in parallel never meet), child processes, sample messages, an exchange
# between two participants, the csm ICP protocol (data/icp). No GoogleTest inside.
add_library(sensornet_testing STATIC src/test_domain.cpp src/child_process.cpp src/fixtures.cpp
  src/loopback_namespace.cpp
  src/exchange.cpp)
target_include_directories(sensornet_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_testing PUBLIC sensornet_dds sensornet_logs)
sensornet_warnings(sensornet_testing)

# sensornet_validation: the checks every input passes at a node's boundary (DDS, recordings,
# logs) before it reaches an algorithm, their bounds (the `input:` config section), the
# odometry plausibility gate, and the per-reason rejection counters NodeStatus carries.
add_library(sensornet_validation STATIC src/input_bounds.cpp src/message_checks.cpp
  src/log_safe.cpp src/odometry_gate.cpp src/rejection_log.cpp)
target_include_directories(sensornet_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_validation PUBLIC sensornet_messages sensornet_config
  PRIVATE spdlog::spdlog)
sensornet_warnings(sensornet_validation)

# Simulation tests: ray casting, device models, noise, walkers, the simulated source.
sensornet_test(sim_test world_test.cpp device_model_test.cpp simulated_lidar_test.cpp
               simulated_lidar_source_test.cpp)
target_link_libraries(sim_test PRIVATE sensornet_sim)

# sensornet-world --trajectory: a raw log's scans at a trajectory's poses, as a corrected log.
find_package(ZLIB REQUIRED)
sensornet_test(corrected_log_test corrected_log_test.cpp ${PROJECT_SOURCE_DIR}/tools/world/corrected_log.cpp)
target_include_directories(corrected_log_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/world)
target_link_libraries(corrected_log_test PRIVATE sensornet_eval sensornet_logs sensornet_geometry
  sensornet_io ZLIB::ZLIB fmt::fmt)

# sensornet-world stopped by a signal mid-log.
sensornet_test(world_cli_test world_cli_test.cpp)
target_compile_definitions(world_cli_test PRIVATE
  SENSORNET_WORLD_BIN="$<TARGET_FILE:sensornet-world>"
  SENSORNET_LOG="${PROJECT_SOURCE_DIR}/data/carmen/intel-corrected.log.gz"
  SENSORNET_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/world_cli_scratch")
add_dependencies(world_cli_test sensornet-world)

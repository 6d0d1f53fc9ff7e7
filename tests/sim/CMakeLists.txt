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

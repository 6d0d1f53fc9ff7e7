# Grid FastSLAM, the algorithm (no DDS).
add_subdirectory(slam)
add_subdirectory(backend)

find_package(nlohmann_json REQUIRED)
# sensornet_robot_node: the node's logic without DDS (odometry buffer, scans held for
# odometry, FastSLAM, what to publish when), shared by the live node, the run over
# recordings and the tests.
add_library(sensornet_robot_node STATIC src/robot_core.cpp src/odometry_buffer.cpp
  src/robot_node_options.cpp src/carmen_input.cpp src/slam_pipeline.cpp)
target_include_directories(sensornet_robot_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_robot_node PUBLIC sensornet_slam sensornet_backend sensornet_config
  sensornet_validation sensornet_messages sensornet_logs
  PRIVATE spdlog::spdlog)
sensornet_warnings(sensornet_robot_node)

# The binary (node/): the DDS shell, the offline runs over a CARMEN log and over recordings.
add_executable(robot_node node/main.cpp node/offline_run.cpp node/recording_run.cpp
  node/slam_outputs.cpp node/live_node.cpp)
target_link_libraries(robot_node PRIVATE sensornet_robot_node sensornet_dds sensornet_logs
  sensornet_mapio sensornet_io sensornet_recording sensornet_app nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog fmt::fmt)
sensornet_warnings(robot_node)
install(TARGETS robot_node RUNTIME DESTINATION bin)

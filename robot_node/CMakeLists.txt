add_subdirectory(slam)

find_package(nlohmann_json REQUIRED)
# The node's logic without DDS (odometry buffer, scans held for odometry, FastSLAM, what to
# publish when), shared by the live node and the run over recordings.
add_library(sensornet_robot_core STATIC robot_core.cpp odometry_buffer.cpp robot_node_options.cpp)
target_include_directories(sensornet_robot_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sensornet_robot_core PUBLIC sensornet_slam sensornet_config sensornet_messages
  PRIVATE spdlog::spdlog)
sensornet_warnings(sensornet_robot_core)

add_executable(robot_node main.cpp offline_run.cpp recording_run.cpp slam_outputs.cpp live_node.cpp)
target_link_libraries(robot_node PRIVATE sensornet_robot_core sensornet_dds sensornet_logs
  sensornet_mapio sensornet_recording sensornet_app nlohmann_json::nlohmann_json CLI11::CLI11)
sensornet_warnings(robot_node)
install(TARGETS robot_node RUNTIME DESTINATION bin)
add_subdirectory(sim)

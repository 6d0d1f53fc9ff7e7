add_subdirectory(slam)

find_package(nlohmann_json REQUIRED)
add_executable(robot_node main.cpp offline_run.cpp robot_node_options.cpp live_node.cpp odometry_buffer.cpp)
target_link_libraries(robot_node PRIVATE sensornet_slam sensornet_config sensornet_dds sensornet_logs sensornet_mapio sensornet_app
  nlohmann_json::nlohmann_json CLI11::CLI11)
sensornet_warnings(robot_node)
install(TARGETS robot_node RUNTIME DESTINATION bin)
add_subdirectory(sim)

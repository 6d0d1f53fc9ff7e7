# sensornet-ros2: the system on the wire as ROS 2 publishes it (docs/ros2.md), with no bridge
# on the ROS side: rt/ topics, ROS type names, ROS 2's bytes and QoS.
add_library(sensornet_ros2_topics STATIC src/ros2_topics.cpp)
target_include_directories(sensornet_ros2_topics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_ros2_topics PUBLIC sensornet_dds_tables)
sensornet_warnings(sensornet_ros2_topics)

add_library(sensornet_ros2 STATIC src/ros2_facade.cpp)
target_link_libraries(sensornet_ros2 PUBLIC sensornet_ros2_topics sensornet_viz sensornet_recording
  sensornet_dds PRIVATE spdlog::spdlog)
sensornet_warnings(sensornet_ros2)

add_executable(sensornet-ros2 ros2_main.cpp)
target_link_libraries(sensornet-ros2 PRIVATE sensornet_ros2 sensornet_app CLI11::CLI11
  spdlog::spdlog)
sensornet_warnings(sensornet-ros2)
install(TARGETS sensornet-ros2 RUNTIME DESTINATION bin)

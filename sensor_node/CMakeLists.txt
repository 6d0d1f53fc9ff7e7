# sensornet_sensor_node: the sensor's own pipeline (local map, motion, options), no DDS. The
# scenario runner and the tests use it as the node does.
add_library(sensornet_sensor_node STATIC src/local_mapper.cpp src/motion_detector.cpp
  src/sensor_node_options.cpp)
target_include_directories(sensornet_sensor_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_sensor_node PUBLIC sensornet_mapping sensornet_config
  sensornet_validation)
sensornet_warnings(sensornet_sensor_node)

# The binary (node/): must stay lean enough for a Pi (no OpenCV, no PCL on its link line;
# map files are PGM only, sensornet_mapping without sensornet_mapio).
add_executable(sensor_node node/main.cpp node/sensor_node.cpp node/source_factory.cpp)
target_link_libraries(sensor_node PRIVATE sensornet_sensor_node sensornet_dds sensornet_app
  sensornet_lidar sensornet_logs sensornet_sim sensornet_worlds CLI11::CLI11)
sensornet_warnings(sensor_node)
install(TARGETS sensor_node RUNTIME DESTINATION bin)
